#pragma once
// The linear model of a scene's plant measured on the simulation itself: finite differences of
// the Bullet model's sampled map around the operating point, the backlash engaged.

#include <Eigen/Dense>
#include <string>

#include "sim/scenario/scenario.h"

namespace gearsim::sim {

/// x(T) = Ad x(0) + Bd u over one control period T of the simulated plant (central differences,
/// every perturbation a fresh plant), and the continuous model it implies, A = logm(Ad) / T and
/// B = (int_0^T e^(A s) ds)^-1 Bd. The state is the analytic model's (Plant::TrueState).
struct NumericLinearization {
  Eigen::MatrixXd ad, bd;  // measured
  Eigen::MatrixXd a, b;    // implied continuous model
  double period_s = 0.0;
  std::string operating_point;  // how it was held, for the report
};

/// Servo: at rest after a warm-up at +1 V that closes every play on its driving flank, then
/// perturbed along the rigid chain (all wheels by their ratios) and in the input, small enough
/// that every mesh stays in contact (checked; throws SimulationError otherwise). Maglev: at
/// (h_eq, 0, i_eq) with V held.
NumericLinearization LinearizeNumerically(const ScenarioConfig& config);

}  // namespace gearsim::sim
