#pragma once
// The reduced linear model of the servo (docs/model.md, section 1): no backlash, L = 0, load axis.

#include <array>

#include "models/servo/servo_plant.h"

namespace gearsim::models {

/// theta_l / V = N k_phi / (s (R J_eq s + R b_eq + N^2 k_phi^2)),  state x = [theta_l, w_l],
///   A = [[0, 1], [0, a]],  a = -(b_eq + (N k_phi)^2 / R) / J_eq,   B = [0, b],  b = N k_phi / (R
///   J_eq), C = [K_T, 0]  (sensor volts).  N is the whole rotor-to-load ratio (gearhead times
///   external).
struct ServoLinearModel {
  double total_ratio = 0.0;  // N
  double j_eq_kg_m2 = 0.0;   // reflected inertia at the load axis
  double b_eq_Nm_s_per_rad = 0.0;
  double a_per_s = 0.0;         // A[1][1]
  double b_rad_per_V_s2 = 0.0;  // B[1]
  double sensor_gain_V_per_rad = 0.0;
  /// theta/V = gain / (s (time_constant s + 1)): gain in rad/(V s), time constant in s.
  double gain_rad_per_V_s = 0.0;
  double time_constant_s = 0.0;
  /// Denominator of theta/V, highest power first: [R J_eq, R b_eq + N^2 k^2, 0]; numerator N k.
  std::array<double, 3> denominator{};
  double numerator = 0.0;
};

ServoLinearModel LinearizeServo(const ServoParams& params);

}  // namespace gearsim::models
