#pragma once

namespace gearsim::models {

/// Immutable once validated.
struct DcMotorParams {
  double resistance_ohm = 2.6;
  double inductance_H = 0.0;                  // 0 = the quasi-static design model, exactly
  double torque_constant_Nm_per_A = 7.67e-3;  // k_phi; also the back-EMF constant in V s/rad
  /// Throws std::invalid_argument naming the field.
  void Validate() const;
};

/// Armature circuit  v = R i + L di/dt + k_phi w,  torque on the rotor  tau = k_phi i.
///
/// Over a step of dt with v and w held, the current is integrated exactly:
///   i(dt) = i_ss + (i0 - i_ss) e^(-dt R/L),   i_ss = (v - k_phi w) / R,
/// and the torque returned is k_phi times the exact mean current over the step, so the update is
/// stable and accurate for any L/R (also far below dt). L = 0 gives i = i_ss, the design model.
class DcMotor {
 public:
  explicit DcMotor(const DcMotorParams& params);

  /// Advances the current over dt_s; returns the mean rotor torque over the step (N m).
  double Step(double voltage_V, double rotor_speed_rad_s, double dt_s);
  /// kLeapfrog (step_scheme.h): the mean torque over the step [t - dt/2, t + dt/2] around an
  /// instant t, the voltage `before_V` on its first half and `after_V` on its second, the speed
  /// that at t; the current is then the one at t + dt/2. With L = 0 the torque is that of the
  /// mean voltage.
  double StepAcross(double before_V, double after_V, double rotor_speed_rad_s, double dt_s);

  double current_A() const { return current_A_; }
  const DcMotorParams& params() const { return params_; }

 private:
  DcMotorParams params_;
  double current_A_ = 0.0;
};

}  // namespace gearsim::models
