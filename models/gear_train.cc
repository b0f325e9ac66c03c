#include "models/gear_train.h"

#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "models/bullet_world.h"
#include "models/mesh_constraint.h"
#include "sim/core/errors.h"

namespace gearsim::models {
namespace {

constexpr int kBodies = 4;
constexpr int kMeshes = 3;
// Stability of the explicit elastic mesh torque in Bullet's symplectic Euler: w_n dt and
// d dt / J_reduced must stay well below the limit 2.
constexpr double kMaxElasticStepProduct = 1.0;

int Index(Body b) { return static_cast<int>(b); }
int Index(Mesh m) { return static_cast<int>(m); }

struct MeshEnds {
  Body driver;
  Body driven;
};
constexpr std::array<MeshEnds, kMeshes> kMeshEnds = {{{Body::kRotor, Body::kMotorGear},
                                                      {Body::kMotorGear, Body::kLoadGear},
                                                      {Body::kLoadGear, Body::kSensorGear}}};

const MeshSpec& SpecOf(const GearTrainParams& p, Mesh m) {
  switch (m) {
    case Mesh::kGearhead:
      return p.gearhead;
    case Mesh::kMotorLoad:
      return p.motor_load;
    case Mesh::kLoadSensor:
      return p.load_sensor;
  }
  GEARSIM_DEMAND(false);
  return p.gearhead;
}

void ValidateGear(const char* name, const GearSpec& g) {
  if (g.teeth < 6)
    throw std::invalid_argument(fmt::format("{}.teeth: must be >= 6, got {}", name, g.teeth));
  if (!(g.module_m > 0.0))
    throw std::invalid_argument(fmt::format("{}.module: must be > 0, got {}", name, g.module_m));
  if (!(g.face_width_m > 0.0))
    throw std::invalid_argument(
        fmt::format("{}.face_width: must be > 0, got {}", name, g.face_width_m));
  if (!(g.mass_kg > 0.0))
    throw std::invalid_argument(fmt::format("{}.mass_kg: must be > 0, got {}", name, g.mass_kg));
  if (g.inertia_kg_m2 && !(*g.inertia_kg_m2 > 0.0)) {
    throw std::invalid_argument(
        fmt::format("{}.inertia_kg_m2: must be > 0, got {}", name, *g.inertia_kg_m2));
  }
}

}  // namespace

double GearSpec::inertia() const {
  if (inertia_kg_m2) return *inertia_kg_m2;
  const double r = pitch_radius_m();
  return 0.5 * mass_kg * r * r;
}

std::array<double, 4> RatiosToLoad(const GearTrainParams& p) {
  const double motor_gear = static_cast<double>(p.load_gear.teeth) / p.motor_gear.teeth;
  const double sensor_gear = static_cast<double>(p.load_gear.teeth) / p.sensor_gear.teeth;
  return {p.gearhead_ratio * motor_gear, motor_gear, 1.0, sensor_gear};
}

std::array<double, 4> PhysicalSense() { return {-1.0, -1.0, 1.0, -1.0}; }

std::array<double, 4> ResolveInertias(const GearTrainParams& p) {
  const auto ratio = RatiosToLoad(p);
  std::array<double, 4> j = {p.rotor_inertia_kg_m2, p.motor_gear.inertia(), p.load_gear.inertia(),
                             p.sensor_gear.inertia()};
  if (p.inertia_mode == InertiaMode::kReflectedTotal) {
    const double others = j[1] * ratio[1] * ratio[1] + j[3] * ratio[3] * ratio[3];
    j[2] = p.load_axis_inertia_kg_m2 - others;
  }
  return j;
}

double ReflectedInertiaAtLoad(const GearTrainParams& p) {
  const auto j = ResolveInertias(p);
  const auto r = RatiosToLoad(p);
  double sum = 0.0;
  for (int i = 0; i < kBodies; ++i) sum += j[i] * r[i] * r[i];
  return sum;  // = InertiasAcrossMotorLoad's two sides
}

SidesOfMotorLoad InertiasAcrossMotorLoad(const GearTrainParams& p) {
  const auto j = ResolveInertias(p);
  const auto r = RatiosToLoad(p);
  SidesOfMotorLoad s;
  for (int i = 0; i < kBodies; ++i) {
    (i <= static_cast<int>(Body::kMotorGear) ? s.driver_kg_m2 : s.driven_kg_m2) +=
        j[i] * r[i] * r[i];
  }
  return s;
}

double ReflectedFrictionAtLoad(const GearTrainParams& p) {
  const double n = RatiosToLoad(p)[0];
  return p.rotor_friction_Nm_s_per_rad * n * n + p.load_friction_Nm_s_per_rad;
}

void GearTrainParams::Validate(double physics_step_s) const {
  if (!(rotor_inertia_kg_m2 > 0.0)) {
    throw std::invalid_argument(
        fmt::format("rotor_inertia_kg_m2: must be > 0, got {}", rotor_inertia_kg_m2));
  }
  if (!(gearhead_ratio > 0.0)) {
    throw std::invalid_argument(fmt::format("gearhead.ratio: must be > 0, got {}", gearhead_ratio));
  }
  ValidateGear("gears.motor", motor_gear);
  ValidateGear("gears.load", load_gear);
  ValidateGear("gears.sensor", sensor_gear);
  const auto j = ResolveInertias(*this);
  if (inertia_mode == InertiaMode::kReflectedTotal && !(j[2] > 0.0)) {
    throw std::invalid_argument(fmt::format(
        "load_inertia_kg_m2: must exceed the motor and sensor gears reflected to the load axis "
        "({:.4g} kg m^2), got {:.4g}; make those wheels lighter or use inertia_mode: per_wheel",
        load_axis_inertia_kg_m2 - j[2], load_axis_inertia_kg_m2));
  }
  const auto ratio = RatiosToLoad(*this);
  for (int m = 0; m < kMeshes; ++m) {
    const MeshSpec& s = SpecOf(*this, static_cast<Mesh>(m));
    // Named as in the scenario file, so the loader can point at the key.
    const std::string name =
        m == 0 ? std::string("gearhead") : std::string("meshes.") + kMeshNames[m];
    if (!(s.backlash_rad >= 0.0)) {
      throw std::invalid_argument(
          fmt::format("{}.backlash: must be >= 0, got {}", name, s.backlash_rad));
    }
    if (!(s.restitution >= 0.0 && s.restitution <= 1.0)) {
      throw std::invalid_argument(
          fmt::format("{}.restitution: must be in [0, 1], got {}", name, s.restitution));
    }
    if (s.law != ContactLaw::kElastic || s.backlash_rad == 0.0) continue;
    if (!(s.stiffness_Nm_per_rad > 0.0)) {
      throw std::invalid_argument(
          fmt::format("{}.stiffness_Nm_per_rad: must be > 0 for the elastic law, got {}", name,
                      s.stiffness_Nm_per_rad));
    }
    if (!(s.damping_Nm_s_per_rad >= 0.0)) {
      throw std::invalid_argument(fmt::format("{}.damping_Nm_s_per_rad: must be >= 0, got {}", name,
                                              s.damping_Nm_s_per_rad));
    }
    // Reduced inertia of the two sides of the mesh, in driven-wheel coordinates; each side is
    // every body joined to it through zero-play (rigid) meshes.
    const int a = Index(kMeshEnds[m].driver);
    const int b = Index(kMeshEnds[m].driven);
    auto reflected = [&](int body) { return j[body] * std::pow(ratio[body] / ratio[b], 2); };
    double j_driver = 0.0, j_driven = 0.0;
    for (int i = a; i >= 0; --i) {
      j_driver += reflected(i);
      if (i == 0 || SpecOf(*this, static_cast<Mesh>(i - 1)).backlash_rad > 0.0) break;
    }
    for (int i = b; i < kBodies; ++i) {
      j_driven += reflected(i);
      if (i == kBodies - 1 || SpecOf(*this, static_cast<Mesh>(i)).backlash_rad > 0.0) break;
    }
    const double j_reduced = j_driver * j_driven / (j_driver + j_driven);
    const double wn_dt = std::sqrt(s.stiffness_Nm_per_rad / j_reduced) * physics_step_s;
    const double damping_dt = s.damping_Nm_s_per_rad / j_reduced * physics_step_s;
    if (wn_dt > kMaxElasticStepProduct || damping_dt > kMaxElasticStepProduct) {
      const double k_max = j_reduced * std::pow(kMaxElasticStepProduct / physics_step_s, 2);
      const double d_max = j_reduced * kMaxElasticStepProduct / physics_step_s;
      throw std::invalid_argument(fmt::format(
          "{}.stiffness_Nm_per_rad: too stiff for physics_step_s = {:g} (the explicit contact "
          "would go unstable); expected stiffness <= {:.4g} and damping <= {:.4g}, got {:g} and "
          "{:g}",
          name, physics_step_s, k_max, d_max, s.stiffness_Nm_per_rad, s.damping_Nm_s_per_rad));
    }
  }
  // The viscous friction torques are applied explicitly too: with b dt / J above 1 (J: every
  // body rigidly joined to the one braked, reflected to its axis) a step overshoots and grows.
  const std::array<std::pair<int, double>, 2> braked = {
      {{Index(Body::kRotor), rotor_friction_Nm_s_per_rad},
       {Index(Body::kLoadGear), load_friction_Nm_s_per_rad}}};
  for (const auto& brake : braked) {
    const int body = brake.first;  // not a structured binding: clang 14 cannot capture one
    const double friction = brake.second;
    double j_group = j[body];
    auto add = [&](int i) { j_group += j[i] * std::pow(ratio[i] / ratio[body], 2); };
    for (int i = body - 1; i >= 0 && SpecOf(*this, static_cast<Mesh>(i)).backlash_rad == 0.0; --i) {
      add(i);
    }
    for (int i = body + 1;
         i < kBodies && SpecOf(*this, static_cast<Mesh>(i - 1)).backlash_rad == 0.0; ++i) {
      add(i);
    }
    if (friction * physics_step_s / j_group > kMaxElasticStepProduct) {
      throw std::invalid_argument(fmt::format(
          "{}: too much friction for physics_step_s = {:g} (the explicit friction torque would "
          "go unstable on {:.4g} kg m^2); expected <= {:.4g}, got {:g}",
          body == Index(Body::kRotor) ? "motor.friction_Nm_s_per_rad"
                                      : "load_friction_Nm_s_per_rad",
          physics_step_s, j_group, kMaxElasticStepProduct * j_group / physics_step_s, friction));
    }
  }
  if (solver_iterations < 1) {
    throw std::invalid_argument(
        fmt::format("solver_iterations: must be >= 1, got {}", solver_iterations));
  }
}

struct GearTrain::Impl {
  BulletWorld bullet;  // declared first: destroyed last
  btMultiBody* body = nullptr;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<MeshConstraint>> constraints;  // only rigid meshes
  std::array<MeshConstraint*, kMeshes> rigid_mesh{};         // null for elastic meshes
  std::array<double, kMeshes> elastic_torque_Nm{};           // along +delta on the driven wheel
  std::array<double, 4> ratio{};
  std::array<double, 4> sense = PhysicalSense();
  std::array<double, kMeshes> coefficient_driver{};  // d(delta)/d(q_driver), physical q
  std::array<double, kMeshes> coefficient_driven{};
  double motor_torque_Nm = 0.0;
  double load_torque_Nm = 0.0;
  double last_dt_s = 1.0;

  ~Impl() {
    for (auto& c : constraints) bullet.world->removeMultiBodyConstraint(c.get());
    for (auto& c : colliders) bullet.world->removeCollisionObject(c.get());
    if (body) {
      bullet.world->removeMultiBody(body);
      delete body;
    }
  }

  double q(int i) const { return body->getJointPos(i); }
  double qd(int i) const { return body->getJointVel(i); }
  double Gap(int m) const {
    return coefficient_driver[m] * q(Index(kMeshEnds[m].driver)) +
           coefficient_driven[m] * q(Index(kMeshEnds[m].driven));
  }
  double GapSpeed(int m) const {
    return coefficient_driver[m] * qd(Index(kMeshEnds[m].driver)) +
           coefficient_driven[m] * qd(Index(kMeshEnds[m].driven));
  }
};

GearTrain::GearTrain(const GearTrainParams& params)
    : params_(params), impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.ratio = RatiosToLoad(params_);
  const auto inertia = ResolveInertias(params_);
  const std::array<const GearSpec*, 4> gear = {&params_.motor_gear, &params_.motor_gear,
                                               &params_.load_gear, &params_.sensor_gear};

  // Wheel centres: load gear right of the motor gear, sensor gear above the load gear; the
  // rotor sits behind the motor gear on its axis. Only the renderer cares about these.
  const double r_motor = params_.motor_gear.pitch_radius_m();
  const double r_load = params_.load_gear.pitch_radius_m();
  const double r_sensor = params_.sensor_gear.pitch_radius_m();
  const std::array<btVector3, 4> centre = {btVector3(0, 0, -0.03), btVector3(0, 0, 0),
                                           btVector3(r_motor + r_load, 0, 0),
                                           btVector3(r_motor + r_load, r_load + r_sensor, 0)};

  s.body = new btMultiBody(kBodies, 0.0, btVector3(0, 0, 0), /*fixedBase=*/true,
                           /*canSleep=*/false);
  for (int i = 0; i < kBodies; ++i) {
    const double radius = i == 0 ? 0.01 : gear[i]->pitch_radius_m();
    const double mass = i == 0 ? 0.05 : gear[i]->mass_kg;
    const double transverse = 0.25 * mass * radius * radius;
    s.body->setupRevolute(i, mass, btVector3(transverse, transverse, inertia[i]), -1,
                          btQuaternion::getIdentity(), btVector3(0, 0, 1), centre[i],
                          btVector3(0, 0, 0), true);
  }
  s.body->finalizeMultiDof();
  s.body->setLinearDamping(0.0);
  s.body->setAngularDamping(0.0);
  s.body->setMaxCoordinateVelocity(kMaxJointSpeed_rad_s);
  s.body->setHasSelfCollision(false);
  s.body->setUseGyroTerm(false);  // every wheel spins about its principal axis
  s.bullet.world->addMultiBody(s.body);
  s.bullet.world->getSolverInfo().m_numIterations = params_.solver_iterations;

  // Bullet solves multibody constraint rows only on links that have a collider; group and mask 0
  // keep them out of collision detection.
  for (int i = 0; i < kBodies; ++i) {
    const double radius = i == 0 ? 0.01 : gear[i]->pitch_radius_m();
    s.shapes.push_back(std::make_unique<btCylinderShapeZ>(btVector3(radius, radius, 0.002)));
    auto collider = std::make_unique<btMultiBodyLinkCollider>(s.body, i);
    collider->setCollisionShape(s.shapes.back().get());
    collider->setWorldTransform(s.body->getLink(i).m_cachedWorldTransform);
    collider->setActivationState(DISABLE_DEACTIVATION);
    s.bullet.world->addCollisionObject(collider.get(), 0, 0);
    s.body->getLink(i).m_collider = collider.get();
    s.colliders.push_back(std::move(collider));
  }

  for (int m = 0; m < kMeshes; ++m) {
    const int a = Index(kMeshEnds[m].driver);
    const int b = Index(kMeshEnds[m].driven);
    // delta = theta_b - (r_b / r_a) theta_a in signal angles, theta = sense * q.
    s.coefficient_driven[m] = s.sense[b];
    s.coefficient_driver[m] = -(s.ratio[b] / s.ratio[a]) * s.sense[a];
    const MeshSpec& spec = SpecOf(params_, static_cast<Mesh>(m));
    if (spec.law == ContactLaw::kElastic && spec.backlash_rad > 0.0) continue;
    auto constraint = std::make_unique<MeshConstraint>(s.body, a, b, s.coefficient_driver[m],
                                                       s.coefficient_driven[m], spec.backlash_rad,
                                                       spec.restitution);
    s.bullet.world->addMultiBodyConstraint(constraint.get());
    s.rigid_mesh[m] = constraint.get();
    s.constraints.push_back(std::move(constraint));
  }
}

GearTrain::~GearTrain() = default;

void GearTrain::SetMotorTorque(double torque_Nm) { impl_->motor_torque_Nm = torque_Nm; }
void GearTrain::SetLoadTorque(double torque_Nm) { impl_->load_torque_Nm = torque_Nm; }

void GearTrain::PreStep() {
  Impl& s = *impl_;
  const int rotor = Index(Body::kRotor);
  const int load = Index(Body::kLoadGear);
  s.body->addJointTorque(rotor, s.sense[rotor] * s.motor_torque_Nm -
                                    params_.rotor_friction_Nm_s_per_rad * s.qd(rotor));
  s.body->addJointTorque(
      load, s.sense[load] * s.load_torque_Nm - params_.load_friction_Nm_s_per_rad * s.qd(load));

  for (int m = 0; m < kMeshes; ++m) {
    s.elastic_torque_Nm[m] = 0.0;
    if (s.rigid_mesh[m]) continue;
    const MeshSpec& spec = SpecOf(params_, static_cast<Mesh>(m));
    const double gap = s.Gap(m);
    const double half = 0.5 * spec.backlash_rad;
    if (std::abs(gap) <= half) continue;
    // Penetration p >= 0 past the flank the gap is at; flank = +1 upper, -1 lower.
    const double flank = gap > 0.0 ? 1.0 : -1.0;
    const double penetration = std::abs(gap) - half;
    const double penetration_speed = flank * s.GapSpeed(m);
    // ElastoBacklash: damping limited by the spring torque (no jump at first contact) and the
    // total never pulls the teeth together.
    const double spring = spec.stiffness_Nm_per_rad * penetration;
    const double damper = spec.damping_Nm_s_per_rad * penetration_speed;
    const double push = std::max(0.0, spring + std::min(spring, damper));
    const double torque_along_delta = -flank * push;  // on the driven wheel, along +delta
    s.elastic_torque_Nm[m] = torque_along_delta;
    // Generalized forces -dV/dq = torque_along_delta * d(delta)/dq for both wheels.
    s.body->addJointTorque(Index(kMeshEnds[m].driven),
                           torque_along_delta * s.coefficient_driven[m]);
    s.body->addJointTorque(Index(kMeshEnds[m].driver),
                           torque_along_delta * s.coefficient_driver[m]);
  }
}

void GearTrain::StepPhysics(double dt_s) {
  impl_->last_dt_s = dt_s;
  impl_->bullet.StepOnce(dt_s);
}

double GearTrain::angle_rad(Body body) const {
  return impl_->sense[Index(body)] * impl_->q(Index(body));
}

double GearTrain::speed_rad_s(Body body) const {
  return impl_->sense[Index(body)] * impl_->qd(Index(body));
}

double GearTrain::gap_rad(Mesh mesh) const { return impl_->Gap(Index(mesh)); }

double GearTrain::mesh_torque_Nm(Mesh mesh) const {
  const int m = Index(mesh);
  if (impl_->rigid_mesh[m]) return impl_->rigid_mesh[m]->driven_torque_Nm(impl_->last_dt_s);
  return impl_->elastic_torque_Nm[m];
}

ContactState GearTrain::contact_state(Mesh mesh) const {
  const int m = Index(mesh);
  const double torque = mesh_torque_Nm(mesh);
  const bool touching =
      impl_->rigid_mesh[m] ? impl_->rigid_mesh[m]->in_contact(impl_->last_dt_s) : torque != 0.0;
  if (!touching) return ContactState::kFree;
  // Driving: the mesh torque pushes the driven wheel along its motion (or, at rest, along +).
  const double speed = speed_rad_s(kMeshEnds[m].driven);
  const double direction = speed != 0.0 ? speed : 1.0;
  return torque * direction >= 0.0 ? ContactState::kDriving : ContactState::kBraking;
}

int GearTrain::solver_fallbacks() const { return impl_->bullet.solver_fallbacks(); }

int GearTrain::impacts(Mesh mesh) const {
  const MeshConstraint* rigid = impl_->rigid_mesh[Index(mesh)];
  return rigid ? rigid->impacts() : 0;
}

void GearTrain::SetState(Body body, double angle_rad, double speed_rad_s) {
  const int i = Index(body);
  impl_->body->setJointPos(i, impl_->sense[i] * angle_rad);
  impl_->body->setJointVel(i, impl_->sense[i] * speed_rad_s);
}

}  // namespace gearsim::models
