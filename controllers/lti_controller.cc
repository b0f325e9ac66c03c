#include "controllers/lti_controller.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gearsim::controllers {
namespace {

double Excess(double value, const CommandLimits& limits) {
  if (value > limits.max) return value - limits.max;
  if (value < limits.min) return limits.min - value;
  return 0.0;
}

// kClamp: keep the new state unless it pushes an already saturated output further out.
bool KeepUpdate(double output_now, double output_next, const CommandLimits& limits) {
  if (limits.anti_windup == AntiWindup::kNone) return true;
  const double now = Excess(output_now, limits);
  return now == 0.0 || Excess(output_next, limits) <= now;
}

}  // namespace

LtiBlock::LtiBlock(const TransferFunction& tf, double period_s, const DiscretizationSpec& spec) {
  tf.Validate();
  model_ = Discretize(Realize(tf), period_s, spec);
  x_ = Eigen::VectorXd::Zero(model_.order());
}

double LtiBlock::Output(double input) const { return OutputFrom(x_, input); }

double LtiBlock::OutputFrom(const Eigen::VectorXd& state, double input) const {
  double y = model_.d(0, 0) * input;
  if (model_.order() > 0) y += (model_.c * state)(0, 0);
  return y;
}

Eigen::VectorXd LtiBlock::NextState(double input) const {
  if (model_.order() == 0) return x_;
  return model_.a * x_ + model_.b * input;
}

void CommandLimits::Validate() const {
  if (!(min < max)) {
    throw std::invalid_argument(
        fmt::format("command_min: must be below command_max, got {} and {}", min, max));
  }
  if (anti_windup == AntiWindup::kBackCalculation) {
    throw std::invalid_argument(
        "anti_windup: back_calculation is for the PID; expected clamp or none");
  }
}

LtiController::LtiController(const TransferFunction& tf, double period_s,
                             const DiscretizationSpec& spec, const CommandLimits& limits)
    : block_(tf, period_s, spec), limits_(limits) {
  limits_.Validate();
}

void LtiController::Update(double, double, std::span<const double> reference,
                           std::span<const double> measurement, std::span<double> command) {
  const double error = reference[0] - measurement[0];
  unsaturated_ = block_.Output(error);
  command[0] = std::clamp(unsaturated_, limits_.min, limits_.max);
  const Eigen::VectorXd next = block_.NextState(error);
  if (KeepUpdate(unsaturated_, block_.OutputFrom(next, error), limits_)) block_.Commit(next);
}

void LtiController::Record(SignalSink& sink) const { sink.Add("controller.u_V", unsaturated_); }

CascadeController::CascadeController(const TransferFunction& inner, const TransferFunction& outer,
                                     double period_s, const DiscretizationSpec& spec,
                                     const CommandLimits& limits)
    : inner_(inner, period_s, spec), outer_(outer, period_s, spec), limits_(limits) {
  limits_.Validate();
}

void CascadeController::Update(double, double, std::span<const double> reference,
                               std::span<const double> measurement, std::span<double> command) {
  const double y = measurement[0];
  const double outer_error = reference[0] - y;
  inner_reference_ = outer_.Output(outer_error);
  const double inner_error = inner_reference_ - y;
  unsaturated_ = inner_.Output(inner_error);
  command[0] = std::clamp(unsaturated_, limits_.min, limits_.max);

  // Judge each block's update by what it would do to v with the other block held.
  const Eigen::VectorXd outer_next = outer_.NextState(outer_error);
  const double v2_next = outer_.OutputFrom(outer_next, outer_error);
  const double v_if_outer = inner_.Output(v2_next - y);
  const Eigen::VectorXd inner_next = inner_.NextState(inner_error);
  const double v_if_inner = inner_.OutputFrom(inner_next, inner_error);
  if (KeepUpdate(unsaturated_, v_if_outer, limits_)) outer_.Commit(outer_next);
  if (KeepUpdate(unsaturated_, v_if_inner, limits_)) inner_.Commit(inner_next);
}

void CascadeController::Reset() {
  inner_.Reset();
  outer_.Reset();
}

void CascadeController::Record(SignalSink& sink) const {
  sink.Add("controller.u_V", unsaturated_);
  sink.Add("controller.inner_reference", inner_reference_);
}

}  // namespace gearsim::controllers
