#include "sim/analysis/numeric_linearization.h"

#include <fmt/format.h>

#include <array>
#include <functional>
#include <memory>
#include <unsupported/Eigen/MatrixFunctions>

#include "models/gear_train.h"
#include "models/maglev_ball.h"
#include "models/servo_plant.h"
#include "sim/core/errors.h"

namespace gearsim::sim {
namespace {

using models::Body;
using models::Mesh;

// One plant placed at the operating point plus dx, ready to be driven with u for a period.
using PerturbedPlant = std::function<std::unique_ptr<models::Plant>(const Eigen::VectorXd& dx)>;

// x(T) of a plant driven by u for `substeps` physics steps from step `first_step`.
Eigen::VectorXd Propagate(models::Plant& plant, double u, long first_step, double physics_step_s,
                          int substeps, long n) {
  models::HoldCommand(plant, {&u, 1}, first_step, substeps, physics_step_s);
  Eigen::VectorXd x(n);
  plant.TrueState({x.data(), static_cast<std::size_t>(n)});
  return x;
}

NumericLinearization Differentiate(const PerturbedPlant& make, const Eigen::VectorXd& dx_size,
                                   double u0, double du, long start_step, const TimeConfig& time,
                                   const std::function<void(const models::Plant&)>& check) {
  const long n = dx_size.size();
  NumericLinearization m;
  m.period_s = time.control_period_s;
  m.ad = Eigen::MatrixXd(n, n);
  m.bd = Eigen::MatrixXd(n, 1);
  auto run = [&](const Eigen::VectorXd& dx, double u) {
    const std::unique_ptr<models::Plant> plant = make(dx);
    const Eigen::VectorXd x =
        Propagate(*plant, u, start_step, time.physics_step_s, time.substeps, n);
    check(*plant);
    return x;
  };
  for (long j = 0; j < n; ++j) {
    Eigen::VectorXd dx = Eigen::VectorXd::Zero(n);
    dx[j] = dx_size[j];
    m.ad.col(j) = (run(dx, u0) - run(-dx, u0)) / (2.0 * dx_size[j]);
  }
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  m.bd.col(0) = (run(zero, u0 + du) - run(zero, u0 - du)) / (2.0 * du);
  const double t = m.period_s;
  m.a = m.ad.log() / t;
  // int_0^T e^(A s) ds is the top-right block of exp([[A, I], [0, 0]] T).
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  augmented.topLeftCorner(n, n) = m.a * t;
  augmented.topRightCorner(n, n) = Eigen::MatrixXd::Identity(n, n) * t;
  const Eigen::MatrixXd gamma = augmented.exp().topRightCorner(n, n);
  m.b = gamma.partialPivLu().solve(m.bd);
  return m;
}

NumericLinearization Servo(const ScenarioConfig& config) {
  models::ServoParams params = config.servo;
  params.disturbance = {};
  params.sensor.noise_std_V = 0.0;
  params.load_kick = {};
  // The rigid chain is measured with every play closed: plastic flanks close it in the warm-up
  // (bouncing ones, e > 0, could still rattle at its end), and in contact e plays no part.
  for (Mesh mesh : {Mesh::kGearhead, Mesh::kMotorLoad, Mesh::kLoadSensor})
    params.train.mesh(mesh).restitution = 0.0;
  constexpr double kBias_V = 1.0, kWarmUp_s = 0.03;
  const auto ratios = models::RatiosToLoad(params.train);
  const TimeConfig& time = config.time;
  const int warm_steps = static_cast<int>(std::lround(kWarmUp_s / time.physics_step_s));
  auto make = [&](const Eigen::VectorXd& dx) {
    auto plant = std::make_unique<models::ServoPlant>(params);
    Propagate(*plant, kBias_V, 0, time.physics_step_s, warm_steps, 2);
    // Along the rigid chain: every wheel moves by its ratio, so no gap changes. Read before any
    // is set: wheels on one link (gear_train.h) move together.
    std::array<std::array<double, 2>, 4> state{};
    for (std::size_t i = 0; i < ratios.size(); ++i) {
      const Body body = static_cast<Body>(i);
      state[i] = {plant->train().angle_rad(body), plant->train().speed_rad_s(body)};
    }
    for (std::size_t i = 0; i < ratios.size(); ++i) {
      plant->train().SetState(static_cast<Body>(i), state[i][0] + ratios[i] * dx[0],
                              state[i][1] + ratios[i] * dx[1]);
    }
    return plant;
  };
  auto engaged = [&](const models::Plant& p) {
    const auto& train = dynamic_cast<const models::ServoPlant&>(p).train();
    for (Mesh mesh : {Mesh::kGearhead, Mesh::kMotorLoad, Mesh::kLoadSensor}) {
      // A mesh without play is a rigid ratio: it cannot open, whatever torque it carries (none,
      // once a heavily braked train runs at its steady speed).
      const models::MeshSpec& spec = params.train.mesh(mesh);
      if (spec.backlash_rad == 0.0 && spec.law != models::ContactLaw::kTeeth) continue;
      if (train.contact_state(mesh) == models::ContactState::kFree) {
        throw SimulationError(kWarmUp_s,
                              std::string(models::kMeshNames[static_cast<int>(mesh)]) + ".contact",
                              "the play opened during the numeric linearization");
      }
    }
  };
  NumericLinearization m =
      Differentiate(make, Eigen::Vector2d(1e-3, 1e-2), kBias_V, 0.05, warm_steps, time, engaged);
  m.operating_point = fmt::format(
      "after {} s at +{} V from rest (every play closed on its driving flank, plastic), perturbed "
      "by "
      "1e-3 rad, 1e-2 rad/s along the rigid chain and +-0.05 V",
      kWarmUp_s, kBias_V);
  return m;
}

NumericLinearization Maglev(const ScenarioConfig& config) {
  models::MaglevParams params = config.maglev;
  params.disturbance = {};
  params.sensor_noise = {};
  const models::MaglevOperatingPoint op = models::OperatingPoint(params);
  auto make = [&](const Eigen::VectorXd& dx) {
    auto plant = std::make_unique<models::MaglevBall>(params);
    plant->SetState(op.gap_m + dx[0], dx[1], op.current_A + dx[2]);
    return plant;
  };
  NumericLinearization m = Differentiate(make, Eigen::Vector3d(1e-6, 1e-5, 1e-5), 0.0, 1e-3, 0,
                                         config.time, [](const models::Plant&) {});
  m.operating_point = fmt::format(
      "at h_eq = {:.6g} m, h' = 0, i_eq = {:.6g} A, V = {:.4g} V, perturbed by 1e-6 m, 1e-5 m/s, "
      "1e-5 A and +-1e-3 V",
      op.gap_m, op.current_A, op.voltage_V);
  return m;
}

}  // namespace

NumericLinearization LinearizeNumerically(const ScenarioConfig& config) {
  return config.plant == PlantKind::kServo ? Servo(config) : Maglev(config);
}

}  // namespace gearsim::sim
