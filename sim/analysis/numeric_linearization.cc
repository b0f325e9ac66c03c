#include "sim/analysis/numeric_linearization.h"

#include <fmt/format.h>

#include <array>
#include <functional>
#include <memory>
#include <unsupported/Eigen/MatrixFunctions>

#include "models/plant.h"
#include "sim/scenario/plant_descriptor.h"

namespace gearsim::sim {
namespace {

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

}  // namespace

NumericLinearization LinearizeNumerically(const ScenarioConfig& config) {
  const NumericProbe probe = DescriptorOf(config).Probe(config);
  NumericLinearization m = Differentiate(probe.make, probe.dx_size, probe.u0, probe.du,
                                         probe.start_step, config.time, probe.check);
  m.operating_point = probe.operating_point;
  return m;
}

}  // namespace gearsim::sim
