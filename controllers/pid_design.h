#pragma once
// The SPEC's frequency-response PID design ("frequency method") for a plant given by its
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

/// kp = a cos(theta), ki = (a w_a / 2)(sqrt(sin^2 theta + (4/b) cos^2 theta) - sin theta),
/// kd = kp^2 / (b ki): the controller puts the loop's crossover at w_a with phase margin m_phi.
PidDesign DesignPidFrequencyMethod(const std::function<std::complex<double>(double)>& plant,
                                   const PidDesignSpec& spec);

}  // namespace gearsim::controllers
