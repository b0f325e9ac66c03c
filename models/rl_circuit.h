#pragma once
// The exact solution of a first-order RL circuit over one step, shared by the motor armature and
// the maglev coil.

#include <cmath>

namespace gearsim::models {

/// L di/dt + R i = R i_ss with i_ss held over a step of dt. With x = dt R/L:
///   i(dt) = i_ss + (i0 - i_ss) e^-x,
///   mean of i over the step   = i_ss + (i0 - i_ss) (1 - e^-x)/x,
///   mean of i^2 over the step = i_ss^2 + 2 i_ss (i0 - i_ss) (1 - e^-x)/x
///                               + (i0 - i_ss)^2 (1 - e^-2x)/(2x).
/// L = 0 (x infinite) gives i = i_ss at once. Exact for any L/R, also far below dt.
struct RlStep {
  double end_A = 0.0;
  double mean_A = 0.0;
  double mean_square_A2 = 0.0;
};

inline RlStep StepRl(double initial_A, double steady_A, double dt_s, double resistance_ohm,
                     double inductance_H) {
  if (inductance_H == 0.0) return {steady_A, steady_A, steady_A * steady_A};
  const double x = dt_s * resistance_ohm / inductance_H;
  const double excess = initial_A - steady_A;
  // 1 - e^-x and its averages without cancellation for small x.
  const double decay = -std::expm1(-x);
  const double mean1 = decay / x;
  const double mean2 = -std::expm1(-2.0 * x) / (2.0 * x);
  return {steady_A + excess * (1.0 - decay), steady_A + excess * mean1,
          steady_A * steady_A + 2.0 * steady_A * excess * mean1 + excess * excess * mean2};
}

}  // namespace gearsim::models
