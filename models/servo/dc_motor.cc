#include "models/servo/dc_motor.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "models/rl_circuit.h"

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
  const RlStep step =
      StepRl(current_A_, steady_A, dt_s, params_.resistance_ohm, params_.inductance_H);
  current_A_ = step.end_A;
  return k * step.mean_A;
}

double DcMotor::StepAcross(double before_V, double after_V, double rotor_speed_rad_s, double dt_s) {
  if (params_.inductance_H == 0.0) return Step(0.5 * (before_V + after_V), rotor_speed_rad_s, dt_s);
  const double first = Step(before_V, rotor_speed_rad_s, 0.5 * dt_s);
  return 0.5 * (first + Step(after_V, rotor_speed_rad_s, 0.5 * dt_s));
}

}  // namespace gearsim::models
