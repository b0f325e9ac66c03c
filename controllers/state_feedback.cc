#include "controllers/state_feedback.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "controllers/linear_analysis.h"
#include "controllers/pole_placement.h"

namespace gearsim::controllers {

void StateFeedbackParams::Validate() const {
  const long n = model.a.rows();
  if (n < 1 || model.a.cols() != n || model.b.rows() != n || model.b.cols() != 1 ||
      model.c.rows() != 1 || model.c.cols() != n) {
    throw std::invalid_argument("model: expected A n x n, B n x 1, C 1 x n");
  }
  if (gain.size() != n || !gain.allFinite()) {
    throw std::invalid_argument(fmt::format("gain: expected {} finite entries, one per state", n));
  }
  if (!std::isfinite(reference_gain)) throw std::invalid_argument("reference_gain: not finite");
  if (integral_gain && !std::isfinite(*integral_gain)) {
    throw std::invalid_argument("integral_gain: not finite");
  }
  if (estimator == Estimator::kObserver) {
    if (static_cast<long>(observer_poles.size()) != n) {
      throw std::invalid_argument(fmt::format(
          "poles_re: expected {} observer poles, one per state, got {}", n, observer_poles.size()));
    }
    for (const auto& p : observer_poles) {
      if (!(p.real() < 0.0)) {
        throw std::invalid_argument(
            fmt::format("poles_re: every observer pole must have a negative real part, got {}{:+}j",
                        p.real(), p.imag()));
      }
    }
    if (!InConjugatePairs(observer_poles)) {
      throw std::invalid_argument(
          "poles_im: complex observer poles must come in conjugate pairs (the same poles_re with "
          "poles_im of both signs)");
    }
    if (NumericalRank(ObservabilityMatrix(model.a, model.c)) < n) {
      throw std::invalid_argument(
          "type: the model is not observable from its output; no observer exists");
    }
  }
  if (estimator == Estimator::kFilteredDerivative) {
    const bool rate_model = n == 2 && model.c(0, 0) != 0.0 && model.c(0, 1) == 0.0 &&
                            model.a(0, 0) == 0.0 && model.a(0, 1) == 1.0;
    if (!rate_model) {
      throw std::invalid_argument(
          "type: a filtered derivative needs x = [y / C0, its rate] (the servo's model); use an "
          "observer");
    }
    if (!(derivative_filter_s > 0.0)) {
      throw std::invalid_argument(
          fmt::format("derivative_filter_s: must be > 0 for a filtered derivative, got {}",
                      derivative_filter_s));
    }
  }
  limits.Validate();
}

namespace {

StateSpace Held(const StateSpace& continuous, double period_s) {
  StateSpace model = continuous;
  model.d = Eigen::MatrixXd::Zero(1, 1);
  return Discretize(model, period_s, {Discretization::kZoh, 0.0});
}

}  // namespace

Eigen::VectorXd ObserverGain(const StateSpace& discrete,
                             const std::vector<std::complex<double>>& continuous_poles,
                             double period_s) {
  // Place eig(Ad - L C) by duality, then M = Ad^-1 L.
  std::vector<std::complex<double>> z;
  for (const auto& p : continuous_poles) z.push_back(std::exp(p * period_s));
  const Eigen::VectorXd l =
      PlaceAckermann(discrete.a.transpose(), discrete.c.transpose(), z).transpose();
  return discrete.a.partialPivLu().solve(l);
}

StateSpace LoopAtPlantInput(const StateFeedbackParams& params, const StateSpace& plant) {
  const long n = plant.a.rows();
  if (!params.integral_gain) return {plant.a, plant.b, params.gain, Eigen::MatrixXd::Zero(1, 1)};
  StateSpace loop;
  loop.a = Eigen::MatrixXd::Zero(n + 1, n + 1);
  loop.a.block(0, 1, 1, n) = plant.c;
  loop.a.block(1, 1, n, n) = plant.a;
  loop.b = Eigen::MatrixXd::Zero(n + 1, 1);
  loop.b.bottomRows(n) = plant.b;
  loop.c = Eigen::MatrixXd(1, n + 1);
  loop.c << *params.integral_gain, params.gain;
  loop.d = Eigen::MatrixXd::Zero(1, 1);
  return loop;
}

SampledLoop SampledClosedLoop(const StateFeedbackParams& params, const StateSpace& plant,
                              double period_s) {
  // z = [x (plant), then x- (observer) or [p_prev, rate_prev] (filtered derivative), then x_I].
  const StateSpace p = Held(plant, period_s);
  const StateSpace m = Held(params.model, period_s);
  const long n = p.order();
  const bool observer = params.estimator == Estimator::kObserver;
  const bool derivative = params.estimator == Estimator::kFilteredDerivative;
  const bool integral = params.integral_gain.has_value();
  const long estimator_states = observer ? n : derivative ? 2 : 0;
  const long size = n + estimator_states + (integral ? 1 : 0);
  const long xi = size - 1;
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  // x^ = E z.
  Eigen::MatrixXd estimate = Eigen::MatrixXd::Zero(n, size);
  if (observer) {
    const Eigen::VectorXd gain = ObserverGain(m, params.observer_poles, period_s);
    estimate.leftCols(n) = gain * params.model.c;
    estimate.middleCols(n, n) = identity - gain * params.model.c;
  } else if (derivative) {
    // position = C x / C0; rate = a rate_prev + (position - p_prev) / (tau + T).
    const double tau = params.derivative_filter_s, c0 = params.model.c(0, 0);
    estimate.block(0, 0, 1, n) = p.c / c0;
    estimate.block(1, 0, 1, n) = p.c / (c0 * (tau + period_s));
    estimate(1, n) = -1.0 / (tau + period_s);
    estimate(1, n + 1) = tau / (tau + period_s);
  } else {
    estimate.leftCols(n) = identity;
  }
  // u = -K x^ - K_I x_I + Nbar r.
  Eigen::RowVectorXd command = -params.gain * estimate;
  if (integral) command[xi] -= *params.integral_gain;
  const double reference_gain = integral ? 0.0 : params.reference_gain;
  SampledLoop loop;
  loop.f = Eigen::MatrixXd::Zero(size, size);
  loop.g = Eigen::MatrixXd::Zero(size, 2);
  loop.h = Eigen::RowVectorXd::Zero(size);
  loop.h.head(n) = p.c;
  // x_next = Ad x + Bd (u + d).
  loop.f.topLeftCorner(n, n) = p.a;
  loop.f.topRows(n) += p.b * command;
  loop.g.topRows(n).col(0) = p.b * reference_gain;
  loop.g.topRows(n).col(1) = p.b;
  if (observer) {  // x-_next = Ad_m x^ + Bd_m u
    loop.f.middleRows(n, n) = m.a * estimate + m.b * command;
    loop.g.middleRows(n, n).col(0) = m.b * reference_gain;
  } else if (derivative) {  // p_prev_next = position, rate_prev_next = rate
    loop.f.row(n) = estimate.row(0);
    loop.f.row(n + 1) = estimate.row(1);
  }
  if (integral) {  // x_I_next = x_I + T (y - r)
    loop.f.block(xi, 0, 1, n) = period_s * p.c;
    loop.f(xi, xi) = 1.0;
    loop.g(xi, 0) = -period_s;
  }
  return loop;
}

StateSpace MeasurementToCommand(const StateFeedbackParams& params, double period_s) {
  if (params.estimator == Estimator::kIdealState) {
    throw std::invalid_argument("an ideal-state controller has no measurement-to-command model");
  }
  const StateSpace m = Held(params.model, period_s);
  const long n = m.order();
  const bool observer = params.estimator == Estimator::kObserver;
  const bool integral = params.integral_gain.has_value();
  const long estimator_states = observer ? n : 2;
  const long size = estimator_states + (integral ? 1 : 0);
  // x^ = E s + e y.
  Eigen::MatrixXd estimate = Eigen::MatrixXd::Zero(n, size);
  Eigen::VectorXd direct = Eigen::VectorXd::Zero(n);
  if (observer) {
    const Eigen::VectorXd gain = ObserverGain(m, params.observer_poles, period_s);
    estimate.leftCols(n) = Eigen::MatrixXd::Identity(n, n) - gain * params.model.c;
    direct = gain;
  } else {  // position = y / C0; rate = a rate_prev + (position - p_prev) / (tau + T)
    const double tau = params.derivative_filter_s, c0 = params.model.c(0, 0);
    direct << 1.0 / c0, 1.0 / (c0 * (tau + period_s));
    estimate(1, 0) = -1.0 / (tau + period_s);
    estimate(1, 1) = tau / (tau + period_s);
  }
  StateSpace c;
  c.c = -params.gain * estimate;
  if (integral) c.c(0, size - 1) -= *params.integral_gain;
  c.d = Eigen::MatrixXd::Constant(1, 1, -params.gain.dot(direct));
  c.a = Eigen::MatrixXd::Zero(size, size);
  c.b = Eigen::MatrixXd::Zero(size, 1);
  if (observer) {  // x-_next = Ad x^ + Bd u
    c.a.topRows(n) = m.a * estimate + m.b * c.c;
    c.b.topRows(n) = m.a * direct + m.b * c.d;
  } else {  // (p_prev, rate_prev)_next = x^
    c.a.topRows(2) = estimate;
    c.b.topRows(2) = direct;
  }
  if (integral) {  // x_I_next = x_I + T y
    c.a(size - 1, size - 1) = 1.0;
    c.b(size - 1, 0) = period_s;
  }
  return c;
}

SteadyStateGains LoopSteadyState(const StateFeedbackParams& params, const StateSpace& plant,
                                 double period_s) {
  const SampledLoop loop = SampledClosedLoop(params, plant, period_s);
  const long size = loop.f.rows();
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(Eigen::MatrixXd::Identity(size, size) - loop.f);
  if (lu.rank() < size) throw std::invalid_argument("the sampled loop has no unique equilibrium");
  const Eigen::RowVectorXd y = loop.h * lu.solve(loop.g);
  return {y[0], y[1]};
}

StateFeedbackController::StateFeedbackController(const StateFeedbackParams& params, double period_s)
    : params_(params), period_s_(period_s) {
  params_.Validate();
  discrete_ = Held(params_.model, period_s);
  const long n = discrete_.order();
  if (params_.estimator == Estimator::kObserver) {
    observer_gain_ = ObserverGain(discrete_, params_.observer_poles, period_s);
  }
  predicted_ = Eigen::VectorXd::Zero(n);
  estimate_ = Eigen::VectorXd::Zero(n);
  for (long i = 0; i < n; ++i) estimate_names_.push_back(fmt::format("controller.x_hat_{}", i));
}

Dimensions StateFeedbackController::dims() const {
  Dimensions d;
  if (params_.estimator == Estimator::kIdealState) {
    d.measurements = static_cast<std::size_t>(params_.model.a.rows());
  }
  return d;
}

void StateFeedbackController::Estimate(std::span<const double> measurement) {
  const Eigen::RowVectorXd& c = params_.model.c;
  switch (params_.estimator) {
    case Estimator::kIdealState:
      for (long i = 0; i < estimate_.size(); ++i) estimate_[i] = measurement[i];
      break;
    case Estimator::kObserver:
      // Before the first sample the best guess is the state that explains y with least norm.
      if (!started_) predicted_ = c.transpose() * (measurement[0] / c.squaredNorm());
      estimate_ = predicted_ + observer_gain_ * (measurement[0] - (c * predicted_)(0, 0));
      break;
    case Estimator::kFilteredDerivative: {
      const double position = measurement[0] / c(0, 0);
      const double tau = params_.derivative_filter_s;
      // Backward Euler of s / (1 + tau s): rate = (tau rate_prev + (p - p_prev)) / (tau + T).
      estimate_[1] =
          started_ ? (tau * estimate_[1] + (position - previous_output_)) / (tau + period_s_) : 0.0;
      estimate_[0] = position;
      previous_output_ = position;
      break;
    }
  }
}

void StateFeedbackController::Update(double, double, std::span<const double> reference,
                                     std::span<const double> measurement,
                                     std::span<double> command) {
  Estimate(measurement);
  started_ = true;
  const double r = reference[0];
  const double y = params_.estimator == Estimator::kIdealState ? (params_.model.c * estimate_)(0, 0)
                                                               : measurement[0];
  const double feedback = (params_.gain * estimate_)(0, 0);
  const CommandLimits& limits = params_.limits;
  if (params_.integral_gain) {
    unsaturated_ = -*params_.integral_gain * integral_ - feedback;
  } else {
    unsaturated_ = -feedback + params_.reference_gain * r;
  }
  const double u = std::clamp(unsaturated_, limits.min, limits.max);
  command[0] = u;
  if (params_.integral_gain) {
    // Forward Euler of x_I' = y - r; clamp anti-windup holds x_I while the step would drive the
    // saturated command further out.
    const double step = period_s_ * (y - r);
    const double push = -*params_.integral_gain * step;
    const bool winding =
        (unsaturated_ > limits.max && push > 0.0) || (unsaturated_ < limits.min && push < 0.0);
    if (limits.anti_windup == AntiWindup::kNone || !winding) integral_ += step;
  }
  // The observer predicts with the command the amplifier actually applies.
  if (params_.estimator == Estimator::kObserver) {
    predicted_ = discrete_.a * estimate_ + discrete_.b * u;
  }
}

void StateFeedbackController::Reset() {
  predicted_.setZero();
  estimate_.setZero();
  integral_ = 0.0;
  previous_output_ = 0.0;
  started_ = false;
  unsaturated_ = 0.0;
}

void StateFeedbackController::Record(SignalSink& sink) const {
  sink.Add("controller.u_V", unsaturated_);
  for (long i = 0; i < estimate_.size(); ++i) sink.Add(estimate_names_[i], estimate_[i]);
  if (params_.integral_gain) sink.Add("controller.x_integral", integral_);
}

}  // namespace gearsim::controllers
