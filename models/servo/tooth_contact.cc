#include "models/servo/tooth_contact.h"

#include <BulletCollision/CollisionShapes/btConvexInternalShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>

#include <algorithm>
#include <cmath>

#include "models/servo/tooth_compliance.h"

namespace gearsim::models {
namespace {

constexpr std::array<Body, 3> kWheels = {Body::kMotorGear, Body::kLoadGear, Body::kSensorGear};
// Each tooth mesh joins two wheels: motor_load the motor and load gears, load_sensor the load
// and sensor gears; the gearhead is never a tooth mesh.
constexpr std::array<std::array<Body, 2>, 3> kMeshWheels = {{{Body::kRotor, Body::kMotorGear},
                                                             {Body::kMotorGear, Body::kLoadGear},
                                                             {Body::kLoadGear, Body::kSensorGear}}};

int Bit(Body b) { return 1 << static_cast<int>(b); }

// One tooth as Bullet sees it: the exact involute region of ToothProfile, extruded along z by
// the face width, in world units. Its core is inset by the margin, which Bullet adds back.
class InvoluteToothShape final : public btConvexInternalAabbCachingShape {
 public:
  InvoluteToothShape(const InvoluteWheel& wheel, const ToothContactSettings& s)
      : profile_(wheel, s.margin_m),
        scale_(s.world_scale),
        half_width_(0.5 * (wheel.face_width_m - 2.0 * s.margin_m) * s.world_scale) {
    m_shapeType = CUSTOM_CONVEX_SHAPE_TYPE;
    setMargin(s.margin_m * s.world_scale);
    recalcLocalAabb();
  }

  btVector3 localGetSupportingVertexWithoutMargin(const btVector3& d) const override {
    const auto p = profile_.Support(d.x(), d.y());
    return btVector3(p[0] * scale_, p[1] * scale_, d.z() >= 0.0 ? half_width_ : -half_width_);
  }
  void batchedUnitVectorGetSupportingVertexWithoutMargin(const btVector3* vectors, btVector3* out,
                                                         int count) const override {
    for (int i = 0; i < count; ++i) out[i] = localGetSupportingVertexWithoutMargin(vectors[i]);
  }
  // Never asked for: a multibody link's inertia is its joint's, set in GearTrain (and a rigid
  // body's is given to it).
  void calculateLocalInertia(btScalar, btVector3& inertia) const override {
    inertia.setValue(0, 0, 0);
  }
  const char* getName() const override { return "InvoluteTooth"; }

 private:
  ToothProfile profile_;
  double scale_, half_width_;
};

}  // namespace

btCompoundShape* MakeWheelShape(const InvoluteWheel& wheel, double phase_rad,
                                const ToothContactSettings& settings,
                                std::vector<std::unique_ptr<btCollisionShape>>& owned) {
  owned.push_back(std::make_unique<InvoluteToothShape>(wheel, settings));
  btCollisionShape* tooth = owned.back().get();
  auto compound = std::make_unique<btCompoundShape>(true, wheel.teeth);
  // The wheel as made: each tooth at its own angle, on the ring off the axis by the eccentricity
  // (gear_geometry.h), in the link's frame turned by the phase.
  const btQuaternion turn(btVector3(0, 0, 1), phase_rad);
  const auto ring = wheel.RingCentre();
  const btVector3 centre = quatRotate(turn, btVector3(ring[0], ring[1], 0.0)) *
                           static_cast<btScalar>(settings.world_scale);
  for (int k = 0; k < wheel.teeth; ++k) {
    btTransform t = btTransform::getIdentity();
    t.setRotation(btQuaternion(btVector3(0, 0, 1), phase_rad + wheel.ToothAngle(k)));
    t.setOrigin(centre);
    compound->addChildShape(t, tooth);
  }
  btCompoundShape* shape = compound.get();
  owned.push_back(std::move(compound));
  return shape;
}

ToothContact::ToothContact(const GearTrainParams& params, const TrainLayout& layout,
                           btMultiBodyDynamicsWorld* world, btMultiBody* body,
                           const std::array<int, 4>& link_of)
    : world_(world),
      scale_(params.tooth_contact.world_scale),
      reach_(params.tooth_contact.speculation_reach) {
  std::array<int, 4> mask{};
  for (int m = 1; m < 3; ++m) {
    tooth_mesh_[m] = params.mesh(static_cast<Mesh>(m)).law == ContactLaw::kTeeth;
    if (!tooth_mesh_[m]) continue;
    const auto [a, b] = kMeshWheels[m];
    mask[static_cast<int>(a)] |= Bit(b);
    mask[static_cast<int>(b)] |= Bit(a);
  }
  // Combined restitution is the product of the two colliders': the load gear takes 1 and each
  // outer wheel its mesh's e.
  const std::array<double, 4> restitution = {0.0, params.motor_load.restitution, 1.0,
                                             params.load_sensor.restitution};
  for (Body wheel : kWheels) {
    const int i = static_cast<int>(wheel);
    const int link = link_of[i];
    centre_world_[i] = btVector3(layout.centre_m[i][0] * scale_, layout.centre_m[i][1] * scale_, 0);
    auto collider = std::make_unique<btMultiBodyLinkCollider>(body, link);
    const GearSpec& gear = params.gear(wheel);
    if (mask[i] != 0) {
      collider->setCollisionShape(
          MakeWheelShape(gear, layout.phase_rad[i], params.tooth_contact, shapes_));
    } else {
      const double r = gear.reference_radius_m() * scale_;
      shapes_.push_back(std::make_unique<btCylinderShapeZ>(btVector3(r, r, 0.002 * scale_)));
      collider->setCollisionShape(shapes_.back().get());
    }
    collider->setWorldTransform(body->getLink(link).m_cachedWorldTransform);
    collider->setFriction(0.0);
    collider->setRollingFriction(0.0);
    collider->setSpinningFriction(0.0);
    collider->setRestitution(restitution[i]);
    collider->setActivationState(DISABLE_DEACTIVATION);
    world->addCollisionObject(collider.get(), mask[i] != 0 ? Bit(wheel) : 0, mask[i]);
    body->getLink(link).m_collider = collider.get();
    collider_[i] = std::move(collider);
  }
  for (int m = 1; m < 3; ++m) {
    if (!tooth_mesh_[m]) continue;
    const auto [driver, driven] = kMeshWheels[m];
    path_[m] = ContactPath(
        MeshGeometryOf(params, static_cast<Mesh>(m)), params.gear(driver), params.gear(driven),
        {centre_world_[static_cast<int>(driver)], centre_world_[static_cast<int>(driven)]}, scale_,
        params.tooth_contact.contact_band_m);
    const MeshSpec& spec = params.mesh(static_cast<Mesh>(m));
    law_[m].friction = spec.tooth_friction;
    if (const auto c = ComplianceOf(params, static_cast<Mesh>(m))) {
      law_[m].compliant = true;
      law_[m].pair_N_per_m = c->pair_N_per_m;
      law_[m].damping_time_s = c->damping_time_s;
      law_[m].contact_ratio = c->contact_ratio;
    }
    shapes_contacts_ = shapes_contacts_ || law_[m].compliant || law_[m].friction > 0.0;
  }
}

ContactPath::ContactPath(const MeshGeometry& mesh, const InvoluteWheel& driver,
                         const InvoluteWheel& driven, const std::array<btVector3, 2>& centre_world,
                         double world_scale, double band_m)
    : centre_(centre_world),
      tip_driver_(driver.tip_radius_m() * world_scale),
      tip_driven_(driven.tip_radius_m() * world_scale),
      // Exact involutes touch on the line of action; the band allows for a pair about to engage.
      width_(band_m * world_scale),
      // Rings off their axes (runout) carry the lines of action with them by up to e_1 + e_2.
      slack_((driver.eccentricity_m() + driven.eccentricity_m()) * world_scale),
      base_pitch_(mesh.base_pitch_m * world_scale),
      driven_tip_(mesh.addendum_contact_ratio[1]) {
  const btVector3 e = (centre_[1] - centre_[0]).normalized(), n(-e.y(), e.x(), 0.0);
  const double a = mesh.operating_pressure_angle_rad;
  pitch_point_ = centre_[0] + e * (mesh.operating_radius_m[0] * world_scale);
  along_upper_ = n * std::cos(a) + e * std::sin(a);
  along_lower_ = n * std::cos(a) - e * std::sin(a);
}

bool ContactPath::Contains(const btVector3& x) const {
  const btVector3 r = x - pitch_point_;
  const double off =
      std::min(std::abs(r.cross(along_upper_).z()), std::abs(r.cross(along_lower_).z()));
  const btVector3 flat(x.x(), x.y(), 0.0);
  const double reach = width_ + slack_;
  return off <= reach && (flat - centre_[0]).length() <= tip_driver_ + reach &&
         (flat - centre_[1]).length() <= tip_driven_ + reach;
}

double ContactPath::PathPosition(const btVector3& x) const {
  // Both lines of action run from the driver's base tangent point towards the driven wheel's;
  // the driven wheel's tip circle crosses them epsilon_2 base pitches before the pitch point.
  const btVector3 r = x - pitch_point_;
  const bool upper = std::abs(r.cross(along_upper_).z()) <= std::abs(r.cross(along_lower_).z());
  return r.dot(upper ? along_upper_ : along_lower_) / base_pitch_ + driven_tip_;
}

double SpeculationThreshold(const btPersistentManifold& pair, const ContactPath& path,
                            double gap_speed_rad_s, double dt_s, double reach) {
  // A pair whose closest points lie off the lines of action (a tip corner coming up to the
  // other flank before the path of contact) closes along a curve, tangentially, to zero at the
  // start of the path: a speculative row would extrapolate it linearly, see a crossing a step
  // early and brake an approach that was never going to hit, kicking the driven wheel off the
  // flank. Such a pair is solved only if it overlaps; on the path the gap is linear in the
  // angles (the involutes' base pitches are equal), and the speculative row is exact.
  bool corner = pair.getNumContacts() > 0;
  for (int j = 0; j < pair.getNumContacts() && corner; ++j) {
    const btManifoldPoint& point = pair.getContactPoint(j);
    corner = point.getDistance() > 0.0 &&
             !path.Contains(0.5 * (point.getPositionWorldOnA() + point.getPositionWorldOnB()));
  }
  if (corner) return 0.0;
  return path.band() + reach * std::abs(gap_speed_rad_s) * path.driven_tip_radius() * dt_s;
}

ToothContact::~ToothContact() {
  for (auto& c : collider_) {
    if (c) world_->removeCollisionObject(c.get());
  }
}

ToothContact::Pairing ToothContact::PairingOf(const btPersistentManifold& manifold) const {
  for (int m = 1; m < 3; ++m) {
    if (!tooth_mesh_[m]) continue;
    const btCollisionObject* driver = collider_[static_cast<int>(kMeshWheels[m][0])].get();
    const btCollisionObject* driven = collider_[static_cast<int>(kMeshWheels[m][1])].get();
    if (manifold.getBody0() == driven && manifold.getBody1() == driver) return {m, true};
    if (manifold.getBody0() == driver && manifold.getBody1() == driven) return {m, false};
  }
  return {};
}

void ToothContact::LimitSpeculation(const std::array<double, 3>& gap_speed_rad_s, double dt_s) {
  btDispatcher* dispatcher = world_->getDispatcher();
  for (int i = 0; i < dispatcher->getNumManifolds(); ++i) {
    btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(i);
    const int m = PairingOf(*manifold).mesh;
    if (m == 0) continue;
    manifold->setContactProcessingThreshold(
        SpeculationThreshold(*manifold, path_[m], gap_speed_rad_s[m], dt_s, reach_));
  }
}

void ToothContact::ApplyContactLaws() {
  if (!shapes_contacts_) return;
  // Bullet's impulses and lengths are in world units: a real stiffness k acts as k / scale^2
  // (the real force is impulse * scale / dt and the real deflection distance / scale), and so
  // does a damping coefficient.
  const double to_world = 1.0 / (scale_ * scale_);
  btDispatcher* dispatcher = world_->getDispatcher();
  for (int i = 0; i < dispatcher->getNumManifolds(); ++i) {
    btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(i);
    const int m = PairingOf(*manifold).mesh;
    if (m == 0) continue;
    const ToothContactLaw& law = law_[m];
    // A pair's manifold may keep an older point beside GJK's new one (on a slow roll it stays
    // where the flanks still overlap): the overlapping points, the ones the spring acts on, share
    // the pair's stiffness.
    int overlapping = 0;
    for (int j = 0; j < manifold->getNumContacts(); ++j) {
      overlapping += manifold->getContactPoint(j).getDistance() < 0.0;
    }
    for (int j = 0; j < manifold->getNumContacts(); ++j) {
      btManifoldPoint& point = manifold->getContactPoint(j);
      point.m_combinedFriction = law.friction;
      if (!law.compliant) continue;
      const double s =
          path_[m].PathPosition(0.5 * (point.getPositionWorldOnA() + point.getPositionWorldOnB()));
      const double k = law.pair_N_per_m * PairStiffnessShare(s, law.contact_ratio) * to_world /
                       std::max(overlapping, 1);
      point.m_combinedContactStiffness1 = k;
      point.m_combinedContactDamping1 = law.damping_time_s * k;
      point.m_contactPointFlags |= BT_CONTACT_FLAG_CONTACT_STIFFNESS_DAMPING;
    }
  }
}

void ToothContact::Read(double dt_s) {
  const auto before = reading_;
  reading_ = {};

  btDispatcher* dispatcher = world_->getDispatcher();
  for (int i = 0; i < dispatcher->getNumManifolds(); ++i) {
    const btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(i);
    const auto [m, driven_is_a] = PairingOf(*manifold);
    if (m == 0) continue;
    const int driven = static_cast<int>(kMeshWheels[m][1]);
    const int driver = static_cast<int>(kMeshWheels[m][0]);
    const bool friction = law_[m].friction > 0.0;
    bool on_path = false;
    for (int j = 0; j < manifold->getNumContacts(); ++j) {
      const btManifoldPoint& point = manifold->getContactPoint(j);
      if (point.getDistance() <= path_[m].band()) {
        reading_[m].touching = true;
        on_path = on_path || path_[m].Contains(
                                 0.5 * (point.getPositionWorldOnA() + point.getPositionWorldOnB()));
      }
      reading_[m].penetration_m =
          std::max(reading_[m].penetration_m, -point.getDistance() / scale_);
      const double impulse = point.getAppliedImpulse();
      if (!(impulse > 0.0)) continue;
      // The normal on B points from B to A: the impulse pushes A along it and B against it, and
      // so does the friction row's along its direction.
      btVector3 on_a = point.m_normalWorldOnB * impulse;
      if (friction) on_a += point.m_lateralFrictionDir1 * point.m_appliedImpulseLateral1;
      const btVector3 push = driven_is_a ? on_a : -on_a;
      const btVector3 at = driven_is_a ? point.getPositionWorldOnA() : point.getPositionWorldOnB();
      const btVector3 at_driver =
          driven_is_a ? point.getPositionWorldOnB() : point.getPositionWorldOnA();
      // Joint angles and inertias are not scaled: the generalized impulse, lever (world) x
      // impulse (world), is the real angular impulse; the real force is impulse * scale / dt.
      reading_[m].driven_torque_Nm += (at - centre_world_[driven]).cross(push).z() / dt_s;
      reading_[m].driver_torque_Nm -= (at_driver - centre_world_[driver]).cross(push).z() / dt_s;
      reading_[m].normal_force_N += impulse * scale_ / dt_s;
    }
    if (on_path) ++reading_[m].pairs_in_contact;
  }
  for (int m = 1; m < 3; ++m) {
    if (!before[m].touching && reading_[m].touching) ++impacts_[m];
  }
}

}  // namespace gearsim::models
