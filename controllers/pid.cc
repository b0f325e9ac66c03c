#include "controllers/pid.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gearsim::controllers {

const char* DifferenceRuleName(DifferenceRule rule) {
  switch (rule) {
    case DifferenceRule::kForwardEuler:
      return "forward_euler";
    case DifferenceRule::kBackwardEuler:
      return "backward_euler";
    case DifferenceRule::kTustin:
      return "tustin";
  }
  return "";
}
namespace {

void DemandFiniteNonNegative(const char* field, double value) {
  if (!std::isfinite(value) || value < 0.0) {
    throw std::invalid_argument(
        fmt::format("{}: must be a finite number >= 0, got {}", field, value));
  }
}

}  // namespace

void PidParams::Validate() const {
  DemandFiniteNonNegative("kp", kp);
  DemandFiniteNonNegative("ki", ki);
  DemandFiniteNonNegative("kd", kd);
  DemandFiniteNonNegative("derivative_filter_s", derivative_filter_s);
  DemandFiniteNonNegative("back_calculation_gain", back_calculation_gain);
  if (!(command_min < command_max)) {
    throw std::invalid_argument(fmt::format("command_min: must be below command_max, got {} and {}",
                                            command_min, command_max));
  }
}

void PidParams::Validate(double period_s) const {
  Validate();
  if (kd == 0.0) return;
  if (derivative == DifferenceRule::kForwardEuler && !(derivative_filter_s > 0.5 * period_s)) {
    throw std::invalid_argument(fmt::format(
        "derivative_discretization: forward_euler needs derivative_filter_s > T / 2 = {:g} s (its "
        "pole 1 - T / tau_L inside the unit circle), got {:g} s",
        0.5 * period_s, derivative_filter_s));
  }
  if (derivative == DifferenceRule::kTustin && !(derivative_filter_s > 0.0)) {
    throw std::invalid_argument(
        "derivative_discretization: tustin needs derivative_filter_s > 0 (without a filter its "
        "pole is -1: the D term would ring at the Nyquist frequency)");
  }
}

DerivativeRecursion DerivativeRecursionOf(const PidParams& p, double period_s) {
  // Without a derivative gain there is no D term, whatever its filter: d stays 0 (forward Euler
  // would divide by tau_L = 0 and turn a P or PI controller's command into NaN).
  if (p.kd == 0.0) return {0.0, 0.0};
  const double tau = p.derivative_filter_s, t = period_s;
  switch (p.derivative) {
    case DifferenceRule::kForwardEuler:
      return {1.0 - t / tau, p.kd / tau};
    case DifferenceRule::kTustin:
      return {(2.0 * tau - t) / (2.0 * tau + t), 2.0 * p.kd / (2.0 * tau + t)};
    case DifferenceRule::kBackwardEuler:
      break;
  }
  return {tau / (tau + t), p.kd / (tau + t)};
}

double IntegratorFeedthrough(DifferenceRule rule) {
  return rule == DifferenceRule::kBackwardEuler ? 1.0 : rule == DifferenceRule::kTustin ? 0.5 : 0.0;
}

Pid::Pid(const PidParams& params) : params_(params) { params_.Validate(); }

void Pid::Update(double /*time_s*/, double dt_s, std::span<const double> reference,
                 std::span<const double> measurement, std::span<double> command) {
  const double error = reference[0] - measurement[0];
  if (!has_previous_error_) {
    previous_error_ = error;
    has_previous_error_ = true;
  }
  if (params_.derivative == DifferenceRule::kBackwardEuler) {  // as the recursion, one rounding
    const double tau = params_.derivative_filter_s;
    derivative_ = (tau * derivative_ + params_.kd * (error - previous_error_)) / (tau + dt_s);
  } else {
    const DerivativeRecursion d = DerivativeRecursionOf(params_, dt_s);
    derivative_ = d.a * derivative_ + d.c * (error - previous_error_);
  }
  previous_error_ = error;

  // The command with the integrator's input v = e; with feedthrough g > 0 it judges the excess.
  const double step = dt_s * params_.ki;
  const double feedthrough = IntegratorFeedthrough(params_.integrator) * step;
  unsaturated_ = feedthrough == 0.0
                     ? params_.kp * error + integral_ + derivative_
                     : params_.kp * error + integral_ + feedthrough * error + derivative_;
  const double excess =
      unsaturated_ - std::clamp(unsaturated_, params_.command_min, params_.command_max);
  double integrator_input = error;
  switch (params_.anti_windup) {
    case AntiWindup::kNone:
      break;
    case AntiWindup::kBackCalculation:
      integrator_input -= params_.back_calculation_gain * excess;
      break;
    case AntiWindup::kClamp:
      // Hold while saturated and the error pushes the same way as the excess.
      if (excess * error > 0.0) integrator_input = 0.0;
      break;
  }
  if (feedthrough != 0.0) {
    unsaturated_ = params_.kp * error + integral_ + feedthrough * integrator_input + derivative_;
  }
  saturated_ = std::clamp(unsaturated_, params_.command_min, params_.command_max);
  command[0] = saturated_;
  integral_ += step * integrator_input;
}

void Pid::Reset() {
  integral_ = 0.0;
  derivative_ = 0.0;
  previous_error_ = 0.0;
  has_previous_error_ = false;
  unsaturated_ = 0.0;
  saturated_ = 0.0;
}

void Pid::Record(SignalSink& sink) const {
  sink.Add("controller.u_V", unsaturated_);
  sink.Add("controller.integral_V", integral_);
}

TransferFunction PidTransferFunction(const PidParams& p) {
  // The terms the controller has, summed: kp, + ki / s, + kd s / (tau s + 1). A term that is
  // absent brings no pole: a P or PD controller has no integrator pole at s = 0 for the loop to
  // carry as a hidden mode (closed-loop "poles" at 0 on a loop that is stable).
  Polynomial num = {p.kp}, den = {1.0};
  if (p.ki != 0.0) {
    num = Add(Multiply(num, {1.0, 0.0}), Multiply({p.ki}, den));
    den = Multiply(den, {1.0, 0.0});
  }
  if (p.kd != 0.0) {
    const double tau = p.derivative_filter_s;
    num = Add(Multiply(num, {tau, 1.0}), Multiply({p.kd, 0.0}, den));
    den = Multiply(den, {tau, 1.0});
  }
  // Trimmed: with tau = 0 the filter's factor (tau s + 1) loses its leading term.
  return {Trimmed(num), Trimmed(den)};
}

StateSpace DiscretePidModel(const PidParams& params, double period_s) {
  // d_k = a d_{k-1} + c (e_k - e_{k-1});  u_k = kp e_k + S_k + g T ki e_k + d_k;
  // S_{k+1} = S_k + T ki e_k.
  const auto [a, c] = DerivativeRecursionOf(params, period_s);
  const double feedthrough = IntegratorFeedthrough(params.integrator) * period_s * params.ki;
  // Without integral action S stays 0 from rest; its mode is put at z = 0 rather than 1, so the
  // realization's poles are the loop's (a P or PD loop is not marginally stable).
  const double hold = params.ki == 0.0 ? 0.0 : 1.0;
  StateSpace m;
  m.a = Eigen::MatrixXd(3, 3);
  m.a << hold, 0.0, 0.0, 0.0, a, -c, 0.0, 0.0, 0.0;
  m.b = Eigen::MatrixXd(3, 1);
  m.b << period_s * params.ki, c, 1.0;
  m.c = Eigen::MatrixXd(1, 3);
  m.c << 1.0, a, -c;
  m.d = Eigen::MatrixXd::Constant(1, 1, params.kp + c + feedthrough);
  return m;
}

}  // namespace gearsim::controllers
