#include "models/servo/gear_train.h"

#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "models/bullet_world.h"
#include "models/servo/gear_train_indices.h"
#include "models/servo/mesh_constraint.h"
#include "models/servo/tooth_contact.h"
#include "sim/core/errors.h"
#include "sim/core/units.h"

namespace gearsim::models {

using namespace train_indices;

struct GearTrain::Impl {
  explicit Impl(bool with_teeth) : bullet(with_teeth), teeth(with_teeth) {}
  BulletWorld bullet;  // declared first: destroyed last
  bool teeth;
  btMultiBody* body = nullptr;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::unique_ptr<ToothContact> tooth_contact;  // the teeth law's colliders and readings
  std::vector<std::unique_ptr<MeshConstraint>> constraints;  // only rigid meshes
  std::array<MeshConstraint*, kMeshes> rigid_mesh{};         // null for elastic meshes
  std::array<double, kMeshes> elastic_torque_Nm{};           // along +delta on the driven wheel
  std::array<double, 4> ratio{};
  std::array<double, 4> sense = PhysicalSense();
  // Body i is joint link[i] of the multibody, turned factor[i] times as far: with a tooth mesh
  // the rotor rides on the motor gear's link (factor N); otherwise every body has its own link.
  std::array<int, 4> link = {0, 1, 2, 3};
  std::array<double, 4> factor = {1.0, 1.0, 1.0, 1.0};
  std::array<double, kMeshes> coefficient_driver{};  // d(delta)/d(q_driver), physical q
  std::array<double, kMeshes> coefficient_driven{};
  double motor_torque_Nm = 0.0;
  double load_torque_Nm = 0.0;
  double last_dt_s = 1.0;
  // A mesh whose two wheels share a link: what it passed on to its driven wheel (signal sense).
  std::array<double, kMeshes> merged_torque_Nm{};
  double sensor_inertia_kg_m2 = 0.0;
  bool Merged(int m) const {
    return link[Index(kMeshEnds[m].driver)] == link[Index(kMeshEnds[m].driven)];
  }
  // kLeapfrog (docs/model.md, section 7a). Bullet's speeds before the last step beside qd, and
  // the weight that extrapolates the speed now from the two: 1/2 for qd = w(t - dt/2) and
  // previous_qd = w(t - 3 dt/2), across an impact too (docs/model.md 7a measures why); 1 after
  // the starting half kick (previous_qd = w(t - dt)); 0 before any step. `starting`:
  // the speeds are the state's own (at construction, after SetState), so the next step is
  // leapfrog's starting half kick, every torque applied at half (the impulse of
  // SetLoadTorque excepted).
  bool leapfrog = false;
  bool starting = true;
  std::array<double, 4> previous_qd{};
  double extrapolation = 0.0;

  ~Impl() {
    for (auto& c : constraints) bullet.world->removeMultiBodyConstraint(c.get());
    for (auto& c : colliders) bullet.world->removeCollisionObject(c.get());
    tooth_contact.reset();
    if (body) {
      bullet.world->removeMultiBody(body);
      delete body;
    }
  }

  // Bullet moves the colliders to the links at the end of a step; after the joints are set by
  // hand (construction, SetState) the next collision detection would see the old poses.
  void SyncColliders() {
    btAlignedObjectArray<btQuaternion> rotation;
    btAlignedObjectArray<btVector3> origin;
    body->forwardKinematics(rotation, origin);
    body->updateCollisionObjectWorldTransforms(rotation, origin);
  }

  double q(int i) const { return factor[i] * body->getJointPos(link[i]); }
  double qd(int i) const { return factor[i] * body->getJointVel(link[i]); }
  // The speed at the state's instant (step_scheme.h): Bullet's own under kSymplecticEuler.
  double SpeedNow(int i) const { return qd(i) + extrapolation * (qd(i) - previous_qd[i]); }
  double KickScale() const { return leapfrog && starting ? 0.5 : 1.0; }
  // A generalized torque on body i (physical sense) as the torque on its link.
  void AddTorque(int i, double torque) { body->addJointTorque(link[i], factor[i] * torque); }
  double Gap(int m) const {
    return coefficient_driver[m] * q(Index(kMeshEnds[m].driver)) +
           coefficient_driven[m] * q(Index(kMeshEnds[m].driven));
  }
  // Bullet's gap speed, the one its position update will use.
  double GapSpeed(int m) const {
    return coefficient_driver[m] * qd(Index(kMeshEnds[m].driver)) +
           coefficient_driven[m] * qd(Index(kMeshEnds[m].driven));
  }
  double GapSpeedNow(int m) const {
    return coefficient_driver[m] * SpeedNow(Index(kMeshEnds[m].driver)) +
           coefficient_driven[m] * SpeedNow(Index(kMeshEnds[m].driven));
  }

  // The constructor's steps: which link each body rides on, the multibody of those links, the
  // teeth law's colliders or the lumped laws' row colliders, and one row per rigid mesh.
  void LinkBodies(const GearTrainParams& params, const std::array<double, 4>& inertia);
  void BuildMultiBody(const GearTrainParams& params, const std::array<double, 4>& inertia);
  void AddTeeth(const GearTrainParams& params);
  void AddRowColliders(const GearTrainParams& params);
  void AddMeshRows(const GearTrainParams& params);
  // Each link's own body, whose angle is the joint's (factor 1) and whose pose it takes: its
  // first wheel (the motor gear for a merged rotor, the load gear for a merged sensor gear), else
  // the rotor.
  std::array<int, 4> OwnBodies() const {
    std::array<int, 4> own = {0, -1, -1, -1};
    for (int i = kBodies - 1; i >= 1; --i) own[link[i]] = i;
    return own;
  }
  int links() const { return link.back() + 1; }
};

namespace {

// The wheel each body is (the rotor's size stands in for the motor gear's: it has no wheel).
std::array<const GearSpec*, 4> WheelsOf(const GearTrainParams& p) {
  return {&p.motor_gear, &p.motor_gear, &p.load_gear, &p.sensor_gear};
}

}  // namespace

// The rotor rides on the motor gear's link (turned N times as far) when the gearhead is a rigid
// ratio, the sensor gear on the load gear's (turned by their physical ratio) when the load-sensor
// mesh is; the teeth law keeps the sensor gear's own link for its colliders.
void GearTrain::Impl::LinkBodies(const GearTrainParams& params,
                                 const std::array<double, 4>& inertia) {
  auto rigid = [](const MeshSpec& spec) {
    return spec.backlash_rad == 0.0 && spec.law != ContactLaw::kTeeth;
  };
  const bool merge = params.merge_rigid_ratios;
  const bool rotor_rides = teeth || (merge && rigid(params.gearhead));
  const bool sensor_rides = !teeth && merge && rigid(params.load_sensor);
  const int motor_link = rotor_rides ? 0 : 1;
  link = {0, motor_link, motor_link + 1, sensor_rides ? motor_link + 1 : motor_link + 2};
  const int sensor = Index(Body::kSensorGear), load = Index(Body::kLoadGear);
  factor = {rotor_rides ? params.gearhead_ratio : 1.0, 1.0, 1.0,
            sensor_rides ? ratio[sensor] / ratio[load] * sense[load] / sense[sensor] : 1.0};
  sensor_inertia_kg_m2 = inertia[sensor];
}

// The wheels stand where the renderer draws them (LayoutOf), in Bullet's world: scaled for the
// teeth law's contact shapes; the lumped laws' joints do not depend on it (every axis is z, every
// centre of mass on its axis), and the rotor sits behind the motor gear.
void GearTrain::Impl::BuildMultiBody(const GearTrainParams& params,
                                     const std::array<double, 4>& inertia) {
  const std::array<const GearSpec*, 4> gear = WheelsOf(params);
  const std::array<int, 4> own = OwnBodies();
  std::array<btVector3, 4> centre;
  const TrainLayout layout = LayoutOf(params);
  const double scale = teeth ? params.tooth_contact.world_scale : 1.0;
  for (int i = 0; i < kBodies; ++i) {
    centre[i] = btVector3(layout.centre_m[i][0], layout.centre_m[i][1], i == 0 ? -0.03 : 0) * scale;
  }
  body = new btMultiBody(links(), 0.0, btVector3(0, 0, 0), /*fixedBase=*/true,
                         /*canSleep=*/false);
  for (int l = 0; l < links(); ++l) {
    const int i = own[l];
    const double radius = i == 0 ? 0.01 : gear[i]->pitch_radius_m();
    const double mass = i == 0 ? 0.05 : gear[i]->mass_kg;
    const double transverse = 0.25 * mass * radius * radius;
    // A link's inertia about its joint: every body on it reflected, e.g. J_mg + N^2 J_m.
    double axial = 0.0;
    for (int b = 0; b < kBodies; ++b) {
      if (link[b] == l) axial += factor[b] * factor[b] * inertia[b];
    }
    body->setupRevolute(l, mass, btVector3(transverse, transverse, axial), -1,
                        btQuaternion::getIdentity(), btVector3(0, 0, 1), centre[i],
                        btVector3(0, 0, 0), true);
  }
  body->finalizeMultiDof();
  body->setLinearDamping(0.0);
  body->setAngularDamping(0.0);
  body->setMaxCoordinateVelocity(kMaxJointSpeed_rad_s);
  body->setHasSelfCollision(teeth);
  body->setUseGyroTerm(false);  // every wheel spins about its principal axis
  bullet.world->addMultiBody(body);
  bullet.world->getSolverInfo().m_numIterations =
      teeth ? params.tooth_contact.solver_iterations : params.solver_iterations;
}

void GearTrain::Impl::AddTeeth(const GearTrainParams& params) {
  btContactSolverInfo& solver = bullet.world->getSolverInfo();
  solver.m_erp2 = params.tooth_contact.erp;
  solver.m_restitutionVelocityThreshold = 0.0;  // in world units: the scaled speeds
  tooth_contact =
      std::make_unique<ToothContact>(params, LayoutOf(params), bullet.world.get(), body, link);
  SyncColliders();
}

// Bullet solves multibody constraint rows only on links that have a collider; group and mask 0
// keep them out of collision detection.
void GearTrain::Impl::AddRowColliders(const GearTrainParams& params) {
  const std::array<const GearSpec*, 4> gear = WheelsOf(params);
  const std::array<int, 4> own = OwnBodies();
  for (int l = 0; l < links(); ++l) {
    const int i = own[l];
    const double radius = i == 0 ? 0.01 : gear[i]->pitch_radius_m();
    shapes.push_back(std::make_unique<btCylinderShapeZ>(btVector3(radius, radius, 0.002)));
    auto collider = std::make_unique<btMultiBodyLinkCollider>(body, l);
    collider->setCollisionShape(shapes.back().get());
    collider->setWorldTransform(body->getLink(l).m_cachedWorldTransform);
    collider->setActivationState(DISABLE_DEACTIVATION);
    bullet.world->addCollisionObject(collider.get(), 0, 0);
    body->getLink(l).m_collider = collider.get();
    colliders.push_back(std::move(collider));
  }
}

// The gap's coefficients of every mesh, and a row for each rigid one whose wheels are on two
// links (an elastic mesh with play pushes in PreStep; the teeth touch through their colliders).
void GearTrain::Impl::AddMeshRows(const GearTrainParams& params) {
  for (int m = 0; m < kMeshes; ++m) {
    const int a = Index(kMeshEnds[m].driver);
    const int b = Index(kMeshEnds[m].driven);
    // delta = theta_b - (r_b / r_a) theta_a in signal angles, theta = sense * q.
    coefficient_driven[m] = sense[b];
    coefficient_driver[m] = -(ratio[b] / ratio[a]) * sense[a];
    const MeshSpec& spec = params.mesh(static_cast<Mesh>(m));
    if (spec.law == ContactLaw::kElastic && spec.backlash_rad > 0.0) continue;
    if (spec.law == ContactLaw::kTeeth || link[a] == link[b]) continue;
    // The row acts on the links: d(delta)/d(q_link) = coefficient * factor.
    auto constraint = std::make_unique<MeshConstraint>(
        body, link[a], link[b], coefficient_driver[m] * factor[a],
        coefficient_driven[m] * factor[b], spec.backlash_rad, spec.restitution);
    bullet.world->addMultiBodyConstraint(constraint.get());
    rigid_mesh[m] = constraint.get();
    constraints.push_back(std::move(constraint));
  }
}

GearTrain::GearTrain(const GearTrainParams& params)
    : params_(params), impl_(std::make_unique<Impl>(params.has_tooth_contact())) {
  Impl& s = *impl_;
  s.leapfrog = params_.step_scheme == StepScheme::kLeapfrog;
  s.ratio = RatiosToLoad(params_);
  const std::array<double, 4> inertia = ResolveInertias(params_);
  s.LinkBodies(params_, inertia);
  s.BuildMultiBody(params_, inertia);
  if (s.teeth) {
    s.AddTeeth(params_);
  } else {
    s.AddRowColliders(params_);
  }
  s.AddMeshRows(params_);
}

GearTrain::~GearTrain() = default;

void GearTrain::SetMotorTorque(double torque_Nm) { impl_->motor_torque_Nm = torque_Nm; }
void GearTrain::SetLoadTorque(double torque_Nm) { impl_->load_torque_Nm = torque_Nm; }
bool GearTrain::starting() const { return impl_->leapfrog && impl_->starting; }

void GearTrain::PreStep() {
  Impl& s = *impl_;
  const int rotor = Index(Body::kRotor);
  const int load = Index(Body::kLoadGear);
  const double kick = s.KickScale();
  s.AddTorque(rotor, kick * (s.sense[rotor] * s.motor_torque_Nm -
                             params_.rotor_friction_Nm_s_per_rad * s.SpeedNow(rotor)));
  s.AddTorque(load, s.sense[load] * s.load_torque_Nm -
                        kick * params_.load_friction_Nm_s_per_rad * s.SpeedNow(load));

  for (int m = 0; m < kMeshes; ++m) {
    s.elastic_torque_Nm[m] = 0.0;
    if (s.rigid_mesh[m]) continue;
    const MeshSpec& spec = params_.mesh(static_cast<Mesh>(m));
    const double gap = s.Gap(m);
    const double half = 0.5 * spec.backlash_rad;
    if (std::abs(gap) <= half) continue;
    // Penetration p >= 0 past the flank the gap is at; flank = +1 upper, -1 lower.
    const double flank = gap > 0.0 ? 1.0 : -1.0;
    const double penetration = std::abs(gap) - half;
    const double penetration_speed = flank * s.GapSpeedNow(m);
    // ElastoBacklash: damping limited by the spring torque (no jump at first contact) and the
    // total never pulls the teeth together.
    const double spring = spec.stiffness_Nm_per_rad * penetration;
    const double damper = spec.damping_Nm_s_per_rad * penetration_speed;
    const double push = std::max(0.0, spring + std::min(spring, damper));
    const double torque_along_delta = -flank * push;  // on the driven wheel, along +delta
    s.elastic_torque_Nm[m] = torque_along_delta;
    // Generalized forces -dV/dq = torque_along_delta * d(delta)/dq for both wheels.
    s.AddTorque(Index(kMeshEnds[m].driven), kick * torque_along_delta * s.coefficient_driven[m]);
    s.AddTorque(Index(kMeshEnds[m].driver), kick * torque_along_delta * s.coefficient_driver[m]);
  }
}

void GearTrain::StepPhysics(double dt_s) {
  Impl& s = *impl_;
  s.last_dt_s = dt_s;
  const int rotor = Index(Body::kRotor);
  const double rotor_speed = s.sense[rotor] * s.SpeedNow(rotor);  // as PreStep's friction saw it
  const double rotor_qd = s.qd(rotor);
  const double kick = s.KickScale();
  for (int i = 0; i < kBodies; ++i) s.previous_qd[i] = s.qd(i);
  if (s.teeth) {
    std::array<double, kMeshes> gap_speed{};
    for (int m = 0; m < kMeshes; ++m) gap_speed[m] = s.GapSpeed(m);
    s.tooth_contact->LimitSpeculation(gap_speed, dt_s);
  }
  s.bullet.StepOnce(dt_s);
  s.extrapolation = !s.leapfrog ? 0.0 : s.starting ? 1.0 : 0.5;
  s.starting = false;
  // What a merged mesh passed on, from the equation of the chain's end it joins (the rotor's:
  // J_m dw/dt = tau_m - b_m w - tau_gearhead / N with the friction as PreStep applied it; the
  // sensor gear's: J_s dw/dt = tau_load_sensor); the acceleration is the step's change of
  // Bullet's speed.
  const int gearhead = Index(Mesh::kGearhead), load_sensor = Index(Mesh::kLoadSensor);
  if (s.Merged(gearhead)) {
    const double acceleration = s.sense[rotor] * (s.qd(rotor) - rotor_qd) / dt_s;
    s.merged_torque_Nm[gearhead] =
        params_.gearhead_ratio *
        (kick * (s.motor_torque_Nm - params_.rotor_friction_Nm_s_per_rad * rotor_speed) -
         params_.rotor_inertia_kg_m2 * acceleration);
  }
  if (s.Merged(load_sensor)) {
    const int sensor = Index(Body::kSensorGear);
    s.merged_torque_Nm[load_sensor] =
        s.sensor_inertia_kg_m2 * s.sense[sensor] * (s.qd(sensor) - s.previous_qd[sensor]) / dt_s;
  }
  if (s.teeth) s.tooth_contact->Read(dt_s);
}

double GearTrain::angle_rad(Body body) const {
  return impl_->sense[Index(body)] * impl_->q(Index(body));
}

double GearTrain::speed_rad_s(Body body) const {
  return impl_->sense[Index(body)] * impl_->SpeedNow(Index(body));
}

double GearTrain::gap_rad(Mesh mesh) const { return impl_->Gap(Index(mesh)); }

double GearTrain::mesh_torque_Nm(Mesh mesh) const {
  const int m = Index(mesh);
  if (impl_->Merged(m)) return impl_->merged_torque_Nm[m];
  if (impl_->tooth_contact && impl_->tooth_contact->is_tooth_mesh(mesh)) {
    // Along +delta on the driven wheel: its signal sense times the physical (+z) torque.
    return impl_->sense[Index(kMeshEnds[m].driven)] *
           impl_->tooth_contact->reading(mesh).driven_torque_Nm;
  }
  if (impl_->rigid_mesh[m]) return impl_->rigid_mesh[m]->driven_torque_Nm(impl_->last_dt_s);
  return impl_->elastic_torque_Nm[m];
}

ContactState GearTrain::contact_state(Mesh mesh) const {
  const int m = Index(mesh);
  const double torque = mesh_torque_Nm(mesh);
  bool touching = torque != 0.0;
  if (impl_->rigid_mesh[m]) {
    touching = impl_->rigid_mesh[m]->in_contact(impl_->last_dt_s);
  } else if (impl_->tooth_contact && impl_->tooth_contact->is_tooth_mesh(mesh)) {
    touching = impl_->tooth_contact->reading(mesh).touching;
    // Touching without load this step: a flank can only push the driven wheel back towards the
    // middle of the play.
    if (touching && torque == 0.0) {
      const double speed = speed_rad_s(kMeshEnds[m].driven);
      return -gap_rad(mesh) * (speed != 0.0 ? speed : 1.0) >= 0.0 ? ContactState::kDriving
                                                                  : ContactState::kBraking;
    }
  } else if (impl_->Merged(m)) {
    touching = std::abs(torque) > MeshConstraint::kMinContactTorque_Nm;  // a rigid ratio
  }
  if (!touching) return ContactState::kFree;
  // Driving: the mesh torque pushes the driven wheel along its motion (or, at rest, along +).
  const double speed = speed_rad_s(kMeshEnds[m].driven);
  const double direction = speed != 0.0 ? speed : 1.0;
  return torque * direction >= 0.0 ? ContactState::kDriving : ContactState::kBraking;
}

int GearTrain::solver_fallbacks() const { return impl_->bullet.solver_fallbacks(); }

int GearTrain::impacts(Mesh mesh) const {
  if (impl_->tooth_contact && impl_->tooth_contact->is_tooth_mesh(mesh)) {
    return impl_->tooth_contact->impacts(mesh);
  }
  const MeshConstraint* rigid = impl_->rigid_mesh[Index(mesh)];
  return rigid ? rigid->impacts() : 0;
}

int GearTrain::tooth_pairs_in_contact(Mesh mesh) const {
  const bool teeth = impl_->tooth_contact && impl_->tooth_contact->is_tooth_mesh(mesh);
  return teeth ? impl_->tooth_contact->reading(mesh).pairs_in_contact : 0;
}

double GearTrain::penetration_m(Mesh mesh) const {
  const bool teeth = impl_->tooth_contact && impl_->tooth_contact->is_tooth_mesh(mesh);
  return teeth ? impl_->tooth_contact->reading(mesh).penetration_m : 0.0;
}

double GearTrain::normal_force_N(Mesh mesh) const {
  const bool teeth = impl_->tooth_contact && impl_->tooth_contact->is_tooth_mesh(mesh);
  return teeth ? impl_->tooth_contact->reading(mesh).normal_force_N : 0.0;
}

void GearTrain::SetState(Body body, double angle_rad, double speed_rad_s) {
  const int i = Index(body);
  // A merged rotor and the motor gear share one link: setting either sets both.
  impl_->body->setJointPos(impl_->link[i], impl_->sense[i] * angle_rad / impl_->factor[i]);
  impl_->body->setJointVel(impl_->link[i], impl_->sense[i] * speed_rad_s / impl_->factor[i]);
  if (impl_->teeth) impl_->SyncColliders();
  impl_->extrapolation = 0.0;  // the speed set is the speed now: leapfrog starts again
  impl_->starting = true;
}

}  // namespace gearsim::models
