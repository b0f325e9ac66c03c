#pragma once

#include <string>

#include "controllers/controller.h"
#include "controllers/transfer_function.h"
#include "sim/core/units.h"

namespace gearsim::controllers {

enum class AntiWindup { kNone, kClamp, kBackCalculation };

/// Named fields instead of a positional list of doubles, so values cannot be swapped. The units
/// are those of the loop: for the servo, error in rad of load angle and command in V.
struct PidParams {
  double kp = 0.0;                   // command per unit error
  double ki = 0.0;                   // command per (error * s)
  double kd = 0.0;                   // command * s per error
  double derivative_filter_s = 0.0;  // tau_L of the D-term filter; 0 = unfiltered difference
  double command_min = -kInfinity;   // actuator limits, e.g. amplifier range in V
  double command_max = +kInfinity;
  AntiWindup anti_windup = AntiWindup::kBackCalculation;
  double back_calculation_gain =
      0.0;  // Ka, per unit command: integrator input Ki (e - Ka (u - u_sat))

  /// Throws std::invalid_argument naming the field and showing the bad value.
  void Validate() const;
};

/// PID in parallel form  C(s) = kp + ki/s + kd s / (1 + tau_L s), output saturated.
///
/// Discretized at the control period Ts, with e_k = r_k - y_k:
///   D:   d_k = tau_L/(tau_L + Ts) d_{k-1} + kd/(tau_L + Ts) (e_k - e_{k-1})   (backward Euler,
///        stable for any tau_L >= 0; the first call takes e_{-1} = e_0, so there is no kick)
///   u_k = kp e_k + x_k + d_k,   u_sat,k = clamp(u_k, command_min, command_max)
///   I:   x_{k+1} = x_k + Ts ki (e_k - Ka (u_k - u_sat,k))   (back-calculation "desaturator")
///        kNone: Ka = 0; kClamp: the integrator holds while the output is saturated and e_k would
///        drive it further into saturation.
/// The integrator uses forward Euler so u_k depends on e_k only through the P and D terms.
class Pid final : public Controller {
 public:
  explicit Pid(const PidParams& params);

  Dimensions dims() const override { return {}; }
  void Update(double time_s, double dt_s, std::span<const double> reference,
              std::span<const double> measurement, std::span<double> command) override;
  void Reset() override;
  void Record(SignalSink& sink) const override;

  double integral() const { return integral_; }
  double unsaturated_command() const { return unsaturated_; }

 private:
  PidParams params_;
  double integral_ = 0.0;
  double derivative_ = 0.0;
  double previous_error_ = 0.0;
  bool has_previous_error_ = false;
  double unsaturated_ = 0.0;
  double saturated_ = 0.0;
};

/// The continuous controller kp + ki/s + kd s / (1 + tau_L s), for the linear analysis. With
/// tau_L = 0 and kd != 0 it is improper (an ideal derivative): it has no realization of its own.
TransferFunction PidTransferFunction(const PidParams& params);

/// Pid's update as a discrete LTI model from e to u, valid while the output is not saturated:
/// state [integral, derivative_prev, e_prev]. For analysis of the sampled loop.
StateSpace DiscretePidModel(const PidParams& params, double period_s);

}  // namespace gearsim::controllers
