#include "controllers/state_feedback.h"

#include <gtest/gtest.h>

#include <cmath>

#include "controllers/pole_placement.h"

namespace gearsim::controllers {
namespace {

// The servo's nominal model in loop units, x = [theta_l, w_l], y = theta_l, written out from
// The parameters of docs/model.md: a = -(N k_phi)^2 / (R J_eq), b = N k_phi / (R J_eq).
StateSpace ServoModel(double a_scale = 1.0) {
  const double n = 14.0, k = 7.67e-3, r = 2.6, j_eq = 3.87e-7 * n * n + 3.42e-5;
  StateSpace s{Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Zero(2, 1),
               Eigen::MatrixXd::Zero(1, 2), Eigen::MatrixXd::Zero(1, 1)};
  s.a(0, 1) = 1.0;
  s.a(1, 1) = -a_scale * (n * k) * (n * k) / (r * j_eq);
  s.b(1, 0) = n * k / (r * j_eq);
  s.c(0, 0) = 1.0;
  return s;
}

StateSpace Held(const StateSpace& s, double period_s) {
  return Discretize(s, period_s, {Discretization::kZoh, 0.0});
}

constexpr double kPeriod = 1e-3;

StateFeedbackParams Feedforward(Estimator estimator) {
  StateFeedbackParams p;
  p.model = ServoModel();
  const StateFeedbackDesign d = DesignFeedforward(p.model.a, p.model.b, p.model.c, 0.15, 0.6);
  p.gain = d.gain;
  p.reference_gain = d.reference_gain;
  p.estimator = estimator;
  for (const auto& pole : d.poles) p.observer_poles.push_back(5.0 * pole);
  p.derivative_filter_s = 2e-3;
  p.limits = {-5.0, 5.0, AntiWindup::kClamp};
  return p;
}

// The feedforward design, or with `integral` the integral one, with limits out of reach.
StateFeedbackParams Unsaturated(Estimator estimator, bool integral) {
  StateFeedbackParams p = Feedforward(estimator);
  p.limits = {-1e9, 1e9, AntiWindup::kClamp};
  if (integral) {
    const StateFeedbackDesign d = DesignIntegral(p.model.a, p.model.b, p.model.c, 0.15, 0.6);
    p.gain = d.gain;
    p.integral_gain = d.integral_gain;
  }
  return p;
}

// Runs the controller on the exact sampled plant (ZOH) with a constant r and input disturbance
// d; returns the output after `steps`.
double SimulateSampled(const StateFeedbackParams& params, const StateSpace& plant, double r,
                       double d, int steps) {
  StateFeedbackController controller(params, kPeriod);
  const StateSpace p = Held(plant, kPeriod);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(p.order());
  for (int k = 0; k < steps; ++k) {
    const double y = (p.c * x)(0, 0);
    double u = 0.0;
    const double ideal[2] = {x[0], x[1]};
    controller.Update(k * kPeriod, kPeriod, {&r, 1},
                      params.estimator == Estimator::kIdealState ? std::span<const double>(ideal)
                                                                 : std::span<const double>(&y, 1),
                      {&u, 1});
    x = p.a * x + p.b * (u + d);
  }
  return (p.c * x)(0, 0);
}

// SampledClosedLoop's matrices are the controller as it runs: from rest, a step in r with a
// constant d gives the same outputs, sample by sample, as the controller object on the sampled
// plant, for every estimator and with the integral state.
TEST(StateFeedbackTest, SampledClosedLoopIsTheControllerAsItRuns) {
  for (Estimator estimator :
       {Estimator::kObserver, Estimator::kFilteredDerivative, Estimator::kIdealState}) {
    for (bool integral : {false, true}) {
      const StateFeedbackParams p = Unsaturated(estimator, integral);
      const StateSpace plant = ServoModel(1.1);
      const SampledLoop loop = SampledClosedLoop(p, plant, kPeriod);
      StateFeedbackController controller(p, kPeriod);
      const StateSpace held = Held(plant, kPeriod);
      Eigen::VectorXd x = Eigen::VectorXd::Zero(2), z = Eigen::VectorXd::Zero(loop.f.rows());
      const double r = 0.3, d = 0.1;
      double worst = 0.0;
      for (int k = 0; k < 300; ++k) {
        const double y = (held.c * x)(0, 0), state[2] = {x[0], x[1]};
        double u = 0.0;
        controller.Update(0.0, kPeriod, {&r, 1},
                          estimator == Estimator::kIdealState ? std::span<const double>(state)
                                                              : std::span<const double>(&y, 1),
                          {&u, 1});
        x = held.a * x + held.b * (u + d);
        z = loop.f * z + loop.g * Eigen::Vector2d(r, d);
        worst = std::max(worst, std::abs((held.c * x)(0, 0) - (loop.h * z)(0, 0)));
      }
      EXPECT_LT(worst, 1e-12) << static_cast<int>(estimator) << " integral " << integral;
    }
  }
}

// MeasurementToCommand is the controller as it runs with r = 0: fed the same measurements
// (an arbitrary sequence from rest), it gives the same commands, for both estimators, with and
// without the integral state.
TEST(StateFeedbackTest, MeasurementToCommandIsTheControllerAsItRuns) {
  for (Estimator estimator : {Estimator::kObserver, Estimator::kFilteredDerivative}) {
    for (bool integral : {false, true}) {
      const StateFeedbackParams p = Unsaturated(estimator, integral);
      const StateSpace model = MeasurementToCommand(p, kPeriod);
      StateFeedbackController controller(p, kPeriod);
      Eigen::VectorXd s = Eigen::VectorXd::Zero(model.order());
      double worst = 0.0, largest = 0.0;
      for (int k = 0; k < 200; ++k) {
        // From y = 0 (the controller's first call seeds its estimator from the first sample).
        const double y = k < 3 ? 0.0 : 0.01 * std::sin(0.37 * k) + 0.004 * std::cos(2.1 * k * k);
        const double r = 0.0;
        double u = 0.0;
        controller.Update(0.0, kPeriod, {&r, 1}, {&y, 1}, {&u, 1});
        const double predicted = (model.c * s)(0, 0) + model.d(0, 0) * y;
        s = model.a * s + model.b * y;
        worst = std::max(worst, std::abs(u - predicted));
        largest = std::max(largest, std::abs(u));
      }
      EXPECT_LT(worst, 1e-12 * largest) << static_cast<int>(estimator) << " integral " << integral;
      EXPECT_GT(largest, 0.0);
    }
  }
  EXPECT_THROW(MeasurementToCommand(Feedforward(Estimator::kIdealState), kPeriod),
               std::invalid_argument);
}

// The current estimator's error poles are exp(p Ts) of the requested continuous ones.
TEST(StateFeedbackTest, ObserverGainPlacesTheDiscretePoles) {
  const StateSpace d = Held(ServoModel(), kPeriod);
  const std::vector<std::complex<double>> poles = {{-100.0, 133.3}, {-100.0, -133.3}};
  const Eigen::VectorXd m = ObserverGain(d, poles, kPeriod);
  const Eigen::VectorXcd eig = (d.a - d.a * m * d.c).eigenvalues();
  for (const auto& p : poles) {
    const std::complex<double> z = std::exp(p * kPeriod);
    const double nearest = std::min(std::abs(eig[0] - z), std::abs(eig[1] - z));
    EXPECT_LT(nearest, 1e-12) << p;
  }
}

// Ideal state: the equilibrium is the continuous one, K1 theta = Nbar r + d with Nbar = K1 for
// this type-1 plant, so alpha = 1 and beta = 1 / K1 = b / w_n^2.
TEST(StateFeedbackTest, SteadyStateOfIdealFeedbackIsTheClosedForm) {
  const StateFeedbackParams p = Feedforward(Estimator::kIdealState);
  const SteadyStateGains g = LoopSteadyState(p, p.model, kPeriod);
  EXPECT_NEAR(g.alpha, 1.0, 1e-12);
  const double wn2 = 400.0 / 0.36;  // sigma^2 / xi^2
  EXPECT_NEAR(g.beta, p.model.b(1, 0) / wn2, 1e-12 * g.beta);
  // The filtered derivative's rate settles to zero, so it has the same equilibrium.
  const SteadyStateGains f =
      LoopSteadyState(Feedforward(Estimator::kFilteredDerivative), p.model, kPeriod);
  EXPECT_NEAR(f.beta, g.beta, 1e-12 * g.beta);
}

// With an observer, d biases the velocity estimate (the model does not know d): the equilibrium
// solve and a long simulation of the controller on the sampled plant must agree, for the
// nominal plant and for a model error.
TEST(StateFeedbackTest, SteadyStateWithObserverMatchesSimulation) {
  const StateFeedbackParams p = Feedforward(Estimator::kObserver);
  for (double a_scale : {1.0, 1.2}) {
    const StateSpace plant = ServoModel(a_scale);
    const SteadyStateGains g = LoopSteadyState(p, plant, kPeriod);
    const double r = 0.5, d = 0.2;
    const double y = SimulateSampled(p, plant, r, d, 4000);
    EXPECT_NEAR(y, g.alpha * r + g.beta * d, 1e-9) << a_scale;
    // The bias makes beta differ from the ideal-state 1 / K1 (by 3.5 % here).
    EXPECT_GT(std::abs(g.beta - 1.0 / p.gain[0]), 0.01 * g.beta);
  }
}

// Integral form: y = r in equilibrium under any d and model error.
TEST(StateFeedbackTest, IntegralRejectsDisturbanceAndModelError) {
  StateFeedbackParams p = Feedforward(Estimator::kObserver);
  const StateFeedbackDesign d = DesignIntegral(p.model.a, p.model.b, p.model.c, 0.15, 0.6);
  p.gain = d.gain;
  p.integral_gain = d.integral_gain;
  const StateSpace plant = ServoModel(1.2);
  const SteadyStateGains g = LoopSteadyState(p, plant, kPeriod);
  EXPECT_NEAR(g.alpha, 1.0, 1e-12);
  EXPECT_NEAR(g.beta, 0.0, 1e-12);
  EXPECT_NEAR(SimulateSampled(p, plant, 0.5, 0.2, 4000), 0.5, 1e-9);
}

// The filtered derivative of a ramp y = v t settles to v (backward Euler of s / (1 + tau s)).
TEST(StateFeedbackTest, FilteredDerivativeOfARamp) {
  StateFeedbackParams p = Feedforward(Estimator::kFilteredDerivative);
  p.gain = Eigen::RowVector2d(0.0, 1.0);  // u = -w^: the command shows the rate estimate
  p.limits = {-1e9, 1e9, AntiWindup::kClamp};
  StateFeedbackController controller(p, kPeriod);
  const double speed = 3.0, r = 0.0;
  double u = 0.0;
  for (int k = 0; k < 200; ++k) {
    const double y = speed * k * kPeriod;
    controller.Update(k * kPeriod, kPeriod, {&r, 1}, {&y, 1}, {&u, 1});
  }
  EXPECT_NEAR(-u, speed, 1e-9);
}

TEST(StateFeedbackTest, RejectsAFilteredDerivativeOnAThreeStateModel) {
  StateFeedbackParams p = Feedforward(Estimator::kFilteredDerivative);
  p.model.a = Eigen::MatrixXd::Identity(3, 3);
  p.model.b = Eigen::MatrixXd::Ones(3, 1);
  p.model.c = Eigen::MatrixXd::Ones(1, 3);
  p.gain = Eigen::RowVector3d(1.0, 1.0, 1.0);
  EXPECT_THROW(p.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace gearsim::controllers
