#pragma once
// The frequency-response PID design ("frequency method") for a plant given by its
// frequency response. Pure math: no Bullet, no files.

#include <complex>
#include <functional>

namespace gearsim::controllers {

struct PidDesignSpec {
  double settling_time_s = 0.0;   // t_s
  double damping = 0.0;           // xi
  double phase_margin_rad = 0.0;  // m_phi
  double derivative_ratio = 4.0;  // b >= 4:  kd = kp^2 / (b ki)
};

struct PidDesign {
  double crossover_rad_s = 0.0;  // w_a = w_a_min = 3 / (xi t_s)
  double plant_magnitude = 0.0;  // |P(j w_a)|
  double plant_phase_rad = 0.0;  // arg P(j w_a), in (-pi, pi]
  double gain_a = 0.0;           // a = 1 / |P(j w_a)|
  double theta_rad = 0.0;        // m_phi - pi - arg P(j w_a)
  double kp = 0.0;
  double ki = 0.0;
  double kd = 0.0;
};

/// xi from the peak overshoot of a second-order step, S = exp(-pi xi / sqrt(1 - xi^2)):
/// xi = -ln S / sqrt(pi^2 + ln^2 S), S = overshoot_pct / 100 in (0, 1).
double DampingFromOvershoot(double overshoot_pct);

/// Phase margin (rad) of the second-order loop w_n^2 / (s (s + 2 xi w_n)):
/// atan(2 xi / sqrt(sqrt(1 + 4 xi^4) - 2 xi^2)).
double PhaseMarginFromDamping(double damping);

/// kp = a cos(theta), ki = (a w_a / 2)(sqrt(sin^2 theta + (4/b) cos^2 theta) - sin theta),
/// kd = kp^2 / (b ki): the controller puts the loop's crossover at w_a with phase margin m_phi.
PidDesign DesignPidFrequencyMethod(const std::function<std::complex<double>(double)>& plant,
                                   const PidDesignSpec& spec);

}  // namespace gearsim::controllers
