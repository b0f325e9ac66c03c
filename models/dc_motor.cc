#include "models/dc_motor.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace gearsim::models {

void DcMotorParams::Validate() const {
  if (!(resistance_ohm > 0.0) || !std::isfinite(resistance_ohm)) {
    throw std::invalid_argument(fmt::format("resistance_ohm: must be > 0, got {}", resistance_ohm));
  }
  if (!(inductance_H >= 0.0) || !std::isfinite(inductance_H)) {
    throw std::invalid_argument(fmt::format("inductance_H: must be >= 0, got {}", inductance_H));
  }
  if (!(torque_constant_Nm_per_A > 0.0) || !std::isfinite(torque_constant_Nm_per_A)) {
    throw std::invalid_argument(
        fmt::format("torque_constant_Nm_per_A: must be > 0, got {}", torque_constant_Nm_per_A));
  }
}

DcMotor::DcMotor(const DcMotorParams& params) : params_(params) { params_.Validate(); }

double DcMotor::Step(double voltage_V, double rotor_speed_rad_s, double dt_s) {
  const double k = params_.torque_constant_Nm_per_A;
  const double steady_A = (voltage_V - k * rotor_speed_rad_s) / params_.resistance_ohm;
  if (params_.inductance_H == 0.0) {
    current_A_ = steady_A;
    return k * steady_A;
  }
  // x = dt / tau_e; decay = 1 - e^-x and its mean (1 - e^-x)/x, both without cancellation.
  const double x = dt_s * params_.resistance_ohm / params_.inductance_H;
  const double decay = -std::expm1(-x);
  const double mean_fraction = decay / x;
  const double initial_excess_A = current_A_ - steady_A;
  const double mean_A = steady_A + initial_excess_A * mean_fraction;
  current_A_ = steady_A + initial_excess_A * (1.0 - decay);
  return k * mean_A;
}

}  // namespace gearsim::models
