#include "controllers/pid_design.h"

#include <cmath>

#include "sim/core/units.h"

namespace gearsim::controllers {

double DampingFromOvershoot(double overshoot_pct) {
  const double l = std::log(overshoot_pct / 100.0);
  return -l / std::sqrt(kPi * kPi + l * l);
}

double PhaseMarginFromDamping(double damping) {
  const double x2 = damping * damping;
  return std::atan(2.0 * damping / std::sqrt(std::sqrt(1.0 + 4.0 * x2 * x2) - 2.0 * x2));
}

PidDesign DesignPidFrequencyMethod(const std::function<std::complex<double>(double)>& plant,
                                   const PidDesignSpec& spec) {
  PidDesign d;
  d.crossover_rad_s = 3.0 / (spec.damping * spec.settling_time_s);
  const std::complex<double> response = plant(d.crossover_rad_s);
  d.plant_magnitude = std::abs(response);
  d.plant_phase_rad = std::arg(response);
  d.gain_a = 1.0 / d.plant_magnitude;
  d.theta_rad = spec.phase_margin_rad - kPi - d.plant_phase_rad;
  const double s = std::sin(d.theta_rad);
  const double c = std::cos(d.theta_rad);
  d.kp = d.gain_a * c;
  d.ki = 0.5 * d.gain_a * d.crossover_rad_s *
         (std::sqrt(s * s + (4.0 / spec.derivative_ratio) * c * c) - s);
  d.kd = d.kp * d.kp / (spec.derivative_ratio * d.ki);
  return d;
}

}  // namespace gearsim::controllers
