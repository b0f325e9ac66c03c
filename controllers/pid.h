#pragma once

#include <string>

#include "controllers/controller.h"
#include "controllers/transfer_function.h"
#include "sim/core/units.h"

namespace gearsim::controllers {

enum class AntiWindup { kNone, kClamp, kBackCalculation };

/// How a continuous element becomes a difference equation at the control period T: s replaced by
/// (z - 1) / T (forward Euler), (z - 1) / (T z) (backward Euler) or (2 / T) (z - 1) / (z + 1)
/// (Tustin, the trapezoidal rule).
enum class DifferenceRule { kForwardEuler, kBackwardEuler, kTustin };
/// The scenario's name of a rule: forward_euler, backward_euler, tustin.
const char* DifferenceRuleName(DifferenceRule rule);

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
  DifferenceRule integrator = DifferenceRule::kForwardEuler;
  DifferenceRule derivative = DifferenceRule::kBackwardEuler;

  /// Throws std::invalid_argument naming the field and showing the bad value.
  void Validate() const;
  /// Validate(), and that the D term's discretization is stable at the control period T: forward
  /// Euler needs tau_L > T / 2 (pole 1 - T / tau_L), Tustin tau_L > 0 (pole -1 at tau_L = 0).
  void Validate(double period_s) const;
};

/// The D term kd s / (1 + tau_L s) by each rule is the recursion d_k = a d_{k-1} + c (e_k -
/// e_{k-1}) with d_{-1} = 0, e_{-1} = e_0:
///   backward Euler  a = tau_L / (tau_L + T),           c = kd / (tau_L + T)
///   forward Euler   a = 1 - T / tau_L,                 c = kd / tau_L
///   Tustin          a = (2 tau_L - T) / (2 tau_L + T), c = 2 kd / (2 tau_L + T)
/// (forward Euler is Simulink's filter state x_f += T (e - x_f) / tau_L, D = kd (e - x_f) /
/// tau_L, with x_f starting at e_0.)
struct DerivativeRecursion {
  double a = 0.0, c = 0.0;
};
DerivativeRecursion DerivativeRecursionOf(const PidParams& params, double period_s);
/// The share of this step's integrator input in this step's command, g: the integrator's output
/// is S_k + g T ki v_k with S_{k+1} = S_k + T ki v_k; 0 forward Euler, 1 backward Euler, 1/2
/// Tustin.
double IntegratorFeedthrough(DifferenceRule rule);

/// PID in parallel form  C(s) = kp + ki/s + kd s / (1 + tau_L s), output saturated.
///
/// Discretized at the control period Ts, with e_k = r_k - y_k (defaults: the integrator by forward
/// Euler, the D term by backward Euler, stable for any tau_L >= 0):
///   D:   d_k = a d_{k-1} + c (e_k - e_{k-1})   (DerivativeRecursionOf; the first call takes
///        e_{-1} = e_0, so there is no kick)
///   u_k = kp e_k + S_k + g Ts ki v_k + d_k,   u_sat,k = clamp(u_k, command_min, command_max)
///   I:   S_{k+1} = S_k + Ts ki v_k,  v_k = e_k - Ka (u_k - u_sat,k)   (back-calculation)
///        kNone: Ka = 0; kClamp: v_k = 0 while the output is saturated and e_k would drive it
///        further into saturation. With g > 0 (backward Euler, Tustin) v_k's excess is judged on
///        the command with v_k = e_k, which keeps the update explicit.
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
