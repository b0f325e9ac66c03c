#include "models/tooth_contact.h"

#include <BulletCollision/CollisionShapes/btCylinderShape.h>

#include <cmath>

namespace gearsim::models {
namespace {

constexpr std::array<Body, 3> kWheels = {Body::kMotorGear, Body::kLoadGear, Body::kSensorGear};
// Each tooth mesh joins two wheels: motor_load the motor and load gears, load_sensor the load
// and sensor gears; the gearhead is never a tooth mesh.
constexpr std::array<std::array<Body, 2>, 3> kMeshWheels = {{{Body::kRotor, Body::kMotorGear},
                                                             {Body::kMotorGear, Body::kLoadGear},
                                                             {Body::kLoadGear, Body::kSensorGear}}};

int Bit(Body b) { return 1 << static_cast<int>(b); }

const MeshSpec& SpecOf(const GearTrainParams& p, int mesh) {
  return mesh == 1 ? p.motor_load : mesh == 2 ? p.load_sensor : p.gearhead;
}

const GearSpec& GearOf(const GearTrainParams& p, Body b) {
  return b == Body::kLoadGear ? p.load_gear : b == Body::kSensorGear ? p.sensor_gear : p.motor_gear;
}

// One tooth as a hull in the wheel's frame (centred on +x), both end faces, scaled to the world.
std::unique_ptr<btConvexHullShape> ToothHull(const InvoluteWheel& wheel,
                                             const ToothContactSettings& s) {
  auto hull = std::make_unique<btConvexHullShape>();
  const double half_width = 0.5 * wheel.face_width_m * s.world_scale;
  for (const auto& p : ToothOutline(wheel, s.flank_samples, s.margin_m)) {
    for (double z : {-half_width, half_width}) {
      hull->addPoint(btVector3(p[0] * s.world_scale, p[1] * s.world_scale, z), false);
    }
  }
  hull->recalcLocalAabb();
  hull->setMargin(s.margin_m * s.world_scale);
  return hull;
}

}  // namespace

ToothContact::ToothContact(const GearTrainParams& params, const TrainLayout& layout,
                           btMultiBodyDynamicsWorld* world, btMultiBody* body,
                           const std::array<int, 4>& link_of)
    : params_(params), world_(world), scale_(params.tooth_contact.world_scale) {
  std::array<int, 4> mask{};
  for (int m = 1; m < 3; ++m) {
    tooth_mesh_[m] = SpecOf(params, m).law == ContactLaw::kTeeth;
    if (!tooth_mesh_[m]) continue;
    const auto [a, b] = kMeshWheels[m];
    mask[static_cast<int>(a)] |= Bit(b);
    mask[static_cast<int>(b)] |= Bit(a);
    const int samples = params.tooth_contact.flank_samples;
    touching_world_[m] = (2.0 * (FlankChordError(GearOf(params, a), samples) +
                                 FlankChordError(GearOf(params, b), samples)) +
                          1e-9) *
                         scale_;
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
    const GearSpec& gear = GearOf(params, wheel);
    if (mask[i] != 0) {
      shapes_.push_back(ToothHull(gear, params.tooth_contact));
      btCollisionShape* tooth = shapes_.back().get();
      auto compound = std::make_unique<btCompoundShape>(true, gear.teeth);
      for (int k = 0; k < gear.teeth; ++k) {
        btTransform t = btTransform::getIdentity();
        t.setRotation(
            btQuaternion(btVector3(0, 0, 1), layout.phase_rad[i] + k * gear.angular_pitch_rad()));
        compound->addChildShape(t, tooth);
      }
      collider->setCollisionShape(compound.get());
      shapes_.push_back(std::move(compound));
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
}

ToothContact::~ToothContact() {
  for (auto& c : collider_) {
    if (c) world_->removeCollisionObject(c.get());
  }
}

void ToothContact::Read(double dt_s) {
  const auto before = reading_;
  reading_ = {};
  std::array<bool, 3> loaded{};
  std::array<int, 3> touching_pairs{};
  btDispatcher* dispatcher = world_->getDispatcher();
  for (int i = 0; i < dispatcher->getNumManifolds(); ++i) {
    const btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(i);
    for (int m = 1; m < 3; ++m) {
      if (!tooth_mesh_[m]) continue;
      const int driver = static_cast<int>(kMeshWheels[m][0]);
      const int driven = static_cast<int>(kMeshWheels[m][1]);
      const bool driven_is_a = manifold->getBody0() == collider_[driven].get() &&
                               manifold->getBody1() == collider_[driver].get();
      const bool driven_is_b = manifold->getBody1() == collider_[driven].get() &&
                               manifold->getBody0() == collider_[driver].get();
      if (!driven_is_a && !driven_is_b) continue;
      bool touching = false;
      for (int j = 0; j < manifold->getNumContacts(); ++j) {
        const btManifoldPoint& point = manifold->getContactPoint(j);
        touching = touching || point.getDistance() <= touching_world_[m];
        const double impulse = point.getAppliedImpulse();
        if (!(impulse > 0.0)) continue;
        loaded[m] = true;
        // The normal on B points from B to A: the impulse pushes A along it and B against it.
        const btVector3 push = point.m_normalWorldOnB * (driven_is_a ? impulse : -impulse);
        const btVector3 at =
            driven_is_a ? point.getPositionWorldOnA() : point.getPositionWorldOnB();
        // Joint angles and inertias are not scaled: the generalized impulse, lever (world) x
        // impulse (world), is the real angular impulse; the real force is impulse * scale / dt.
        reading_[m].driven_torque_Nm += (at - centre_world_[driven]).cross(push).z() / dt_s;
        reading_[m].normal_force_N += impulse * scale_ / dt_s;
      }
      if (touching) ++touching_pairs[m];
    }
  }
  for (int m = 1; m < 3; ++m) {
    reading_[m].pairs_in_contact = loaded[m] ? touching_pairs[m] : 0;
    if (before[m].pairs_in_contact == 0 && reading_[m].pairs_in_contact > 0) ++impacts_[m];
  }
}

}  // namespace gearsim::models
