#include "models/maglev/maglev_ball.h"

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletDynamics/ConstraintSolver/btSequentialImpulseConstraintSolver.h>
#include <BulletDynamics/Dynamics/btDiscreteDynamicsWorld.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "models/rl_circuit.h"
#include "sim/core/errors.h"
#include "sim/core/units.h"

namespace gearsim::models {
namespace {

constexpr double kPlateHalfThickness_m = 0.05;
// Bullet's default 4 cm collision margin would round the plates' faces; keep it tiny.
constexpr double kMargin_m = 1e-4;
// Gaps within this of the magnet face or the floor count as touching (Bullet's contact solver
// keeps the ball at the surface to about this).
constexpr double kTouching_m = 1e-5;

void DemandPositive(const char* field, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument(fmt::format("{}: must be > 0, got {}", field, value));
  }
}

}  // namespace

void MaglevParams::Validate() const {
  DemandPositive("mass_kg", mass_kg);
  DemandPositive("inductance_H", inductance_H);
  DemandPositive("resistance_ohm", resistance_ohm);
  DemandPositive("force_constant_N_m2_per_A2", force_constant_N_m2_per_A2);
  DemandPositive("gravity_m_s2", gravity_m_s2);
  DemandPositive("nominal_voltage_V", nominal_voltage_V);
  DemandPositive("ball_radius_m", ball_radius_m);
  DemandPositive("min_gap_m", min_gap_m);
  DemandPositive("sample_period_s", sample_period_s);
  if (!(sensor_noise.level_m >= 0.0)) {
    throw std::invalid_argument(
        fmt::format("sensor.noise level: must be >= 0, got {}", sensor_noise.level_m));
  }
  if (sensor_noise.kind == PositionNoiseParams::Kind::kSine)
    DemandPositive("sensor.frequency_Hz", sensor_noise.frequency_Hz);
  if (sensor_noise.kind == PositionNoiseParams::Kind::kBandLimited)
    DemandPositive("sensor.cutoff_Hz", sensor_noise.cutoff_Hz);
  if (!(damping_N_s_per_m >= 0.0)) {
    throw std::invalid_argument(
        fmt::format("damping_N_s_per_m: must be >= 0, got {}", damping_N_s_per_m));
  }
  if (!(restitution >= 0.0 && restitution <= 1.0)) {
    throw std::invalid_argument(fmt::format("restitution: must be in [0, 1], got {}", restitution));
  }
  if (!(amplifier_min_V < amplifier_max_V)) {
    throw std::invalid_argument(fmt::format("amplifier.min_V: must be below max_V, got {} and {}",
                                            amplifier_min_V, amplifier_max_V));
  }
  const MaglevOperatingPoint op = OperatingPoint(*this);
  const double room_m = floor_gap_m - 2.0 * ball_radius_m;
  if (!(op.gap_m < room_m)) {
    throw std::invalid_argument(fmt::format(
        "floor_gap_m: the ball must fit between the magnet and the floor at h_eq = {:.4g} m "
        "(needs floor_gap_m > {:.4g}), got {}",
        op.gap_m, op.gap_m + 2.0 * ball_radius_m, floor_gap_m));
  }
  const double start = initial_gap_m > 0.0 ? initial_gap_m : op.gap_m;
  if (initial_gap_m < 0.0 || start > room_m) {
    throw std::invalid_argument(fmt::format(
        "initial_gap_m: the ball must start between the magnet face (0) and the floor ({:.4g} m), "
        "got {}",
        room_m, initial_gap_m));
  }
}

MaglevOperatingPoint OperatingPoint(const MaglevParams& p) {
  MaglevOperatingPoint op;
  op.voltage_V = p.nominal_voltage_V;
  op.current_A = p.nominal_voltage_V / p.resistance_ohm;
  op.gap_m = op.current_A * std::sqrt(p.force_constant_N_m2_per_A2 / (p.mass_kg * p.gravity_m_s2));
  return op;
}

MaglevLinearModel LinearizeMaglev(const MaglevParams& p) {
  const MaglevOperatingPoint op = OperatingPoint(p);
  MaglevLinearModel m;
  m.a(0, 1) = 1.0;
  m.a(1, 0) = 2.0 * p.gravity_m_s2 / op.gap_m;
  m.a(1, 1) = -p.damping_N_s_per_m / p.mass_kg;
  m.a(1, 2) = -2.0 * p.gravity_m_s2 / op.current_A;
  m.a(2, 2) = -p.resistance_ohm / p.inductance_H;
  m.b[2] = 1.0 / p.inductance_H;
  return m;
}

struct MaglevBall::Impl {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &configuration};
  btSphereShape ball_shape;
  btBoxShape magnet_shape{btVector3(0.05, 0.05, kPlateHalfThickness_m)};
  btBoxShape floor_shape{btVector3(0.2, 0.2, kPlateHalfThickness_m)};
  std::unique_ptr<btRigidBody> ball, magnet, floor;
  double radius_m;

  explicit Impl(const MaglevParams& p) : ball_shape(p.ball_radius_m), radius_m(p.ball_radius_m) {
    world.setGravity(btVector3(0, 0, -p.gravity_m_s2));
    magnet_shape.setMargin(kMargin_m);
    floor_shape.setMargin(kMargin_m);
    // The magnet's face is the plane z = 0, facing down; the floor's top is z = -floor_gap.
    magnet = MakeStatic(&magnet_shape, kPlateHalfThickness_m);
    floor = MakeStatic(&floor_shape, -p.floor_gap_m - kPlateHalfThickness_m);
    btVector3 inertia(0, 0, 0);
    ball_shape.calculateLocalInertia(p.mass_kg, inertia);
    btRigidBody::btRigidBodyConstructionInfo info(p.mass_kg, nullptr, &ball_shape, inertia);
    ball = std::make_unique<btRigidBody>(info);
    ball->setLinearFactor(btVector3(0, 0, 1));  // vertical only
    ball->setAngularFactor(btVector3(0, 0, 0));
    ball->setDamping(0.0, 0.0);  // the viscous b is applied as a force
    ball->setRestitution(p.restitution);
    ball->setFriction(0.0);
    ball->setActivationState(DISABLE_DEACTIVATION);
    world.addRigidBody(ball.get());
    world.addRigidBody(magnet.get());
    world.addRigidBody(floor.get());
  }

  std::unique_ptr<btRigidBody> MakeStatic(btCollisionShape* shape, double centre_z) {
    btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, shape);
    info.m_startWorldTransform.setOrigin(btVector3(0, 0, centre_z));
    auto body = std::make_unique<btRigidBody>(info);
    body->setRestitution(1.0);  // the combined restitution is the ball's
    body->setFriction(0.0);
    return body;
  }

  ~Impl() {
    world.removeRigidBody(ball.get());
    world.removeRigidBody(magnet.get());
    world.removeRigidBody(floor.get());
  }

  double Gap() const { return -ball->getWorldTransform().getOrigin().z() - radius_m; }
  double Speed() const { return -ball->getLinearVelocity().z(); }
};

MaglevBall::MaglevBall(const MaglevParams& params)
    : params_(params),
      operating_point_(OperatingPoint(params)),
      noise_(params.sensor_noise, params.sample_period_s) {
  params_.Validate();
  impl_ = std::make_unique<Impl>(params_);
  const double gap = params_.initial_gap_m > 0.0 ? params_.initial_gap_m : operating_point_.gap_m;
  const double current =
      params_.initial_current_A >= 0.0 ? params_.initial_current_A : operating_point_.current_A;
  SetState(gap, params_.initial_speed_m_s, current);
  commanded_V_ = operating_point_.voltage_V;
}

MaglevBall::~MaglevBall() = default;

double MaglevBall::gap_m() const { return impl_->Gap(); }
double MaglevBall::speed_m_s() const { return impl_->Speed(); }

void MaglevBall::SetState(double gap_m, double speed_m_s, double current_A) {
  btTransform transform = btTransform::getIdentity();
  transform.setOrigin(btVector3(0, 0, -(gap_m + params_.ball_radius_m)));
  impl_->ball->setWorldTransform(transform);
  impl_->ball->setLinearVelocity(btVector3(0, 0, -speed_m_s));
  current_A_ = current_A;
}

void MaglevBall::ApplyCommand(std::span<const double> command) {
  commanded_V_ = std::clamp(operating_point_.voltage_V + command[0], params_.amplifier_min_V,
                            params_.amplifier_max_V);
}

void MaglevBall::PreStep(double time_s, double dt_s) {
  applied_V_ = commanded_V_ + params_.disturbance.At(time_s);
  const RlStep coil = StepRl(current_A_, applied_V_ / params_.resistance_ohm, dt_s,
                             params_.resistance_ohm, params_.inductance_H);
  current_A_ = coil.end_A;
  const double gap = std::max(impl_->Gap(), params_.min_gap_m);
  force_N_ = params_.force_constant_N_m2_per_A2 * coil.mean_square_A2 / (gap * gap);
  // Up is +z; h' = -z'.
  const double damping_N = params_.damping_N_s_per_m * impl_->Speed();
  impl_->ball->applyCentralForce(btVector3(0, 0, force_N_ + damping_N));
}

void MaglevBall::StepPhysics(double dt_s) { impl_->world.stepSimulation(dt_s, 0); }

void MaglevBall::PostStep(double time_s) {
  time_s_ = time_s;
  const double gap = impl_->Gap();
  if (!std::isfinite(gap) || !std::isfinite(impl_->Speed()) || !std::isfinite(current_A_)) {
    throw SimulationError(time_s, "ball.gap_m", "the ball's state is not finite");
  }
  // The contact keeps the ball between the plates; past them the force outran the contact
  // solver (a huge current at a tiny gap) and the state means nothing any more.
  if (gap < -params_.ball_radius_m || gap > params_.floor_gap_m) {
    throw SimulationError(time_s, "ball.gap_m",
                          fmt::format("the ball left the space between the magnet and the floor "
                                      "(h = {:.4g} m)",
                                      gap));
  }
  const bool magnet = gap <= kTouching_m;
  const bool floor = gap >= params_.floor_gap_m - 2.0 * params_.ball_radius_m - kTouching_m;
  if (magnet && !touching_magnet_) events_.push_back({time_s, "ball touched the magnet"});
  if (floor && !touching_floor_) events_.push_back({time_s, "ball hit the floor"});
  touching_magnet_ = magnet;
  touching_floor_ = floor;
}

void MaglevBall::Measure(std::span<double> measurement) {
  measured_gap_m_ = impl_->Gap() + noise_.Sample(time_s_);
  measurement[0] = measured_gap_m_ - operating_point_.gap_m;
  if (measurement.size() > 1) measurement[1] = current_A_ - operating_point_.current_A;
}

void MaglevBall::TrueState(std::span<double> state) const {
  state[0] = gap_m() - operating_point_.gap_m;
  state[1] = speed_m_s();
  state[2] = current_A_ - operating_point_.current_A;
}

void MaglevBall::Record(SignalSink& sink) const {
  sink.Add("ball.gap_m", impl_->Gap());
  sink.Add("ball.gap_mm", MToMm(impl_->Gap()));
  sink.Add("ball.speed_m_s", impl_->Speed());
  sink.Add("sensor.gap_m", measured_gap_m_);
  sink.Add("coil.voltage_V", applied_V_);
  sink.Add("amplifier.u_sat_V", commanded_V_);
  sink.Add("coil.current_A", current_A_);
  sink.Add("magnet.force_N", force_N_);
  sink.Add("ball.touching_magnet", touching_magnet_ ? 1.0 : 0.0);
  sink.Add("ball.touching_floor", touching_floor_ ? 1.0 : 0.0);
}

}  // namespace gearsim::models
