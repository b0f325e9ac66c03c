#include "controllers/pid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

namespace gearsim::controllers {
namespace {

constexpr double kTs_s = 1e-3;

double Update(Pid& pid, double time_s, double reference, double measurement) {
  double command = 0.0;
  pid.Update(time_s, kTs_s, {&reference, 1}, {&measurement, 1}, {&command, 1});
  return command;
}

// Constant error e, no saturation: the command is kp e + ki e k Ts at step k (forward-Euler
// integrator, updated after the output), and the D term stays 0 because e never changes.
TEST(PidTest, OpenLoopStepIsProportionalPlusRampingIntegral) {
  PidParams params;
  params.kp = 2.0;
  params.ki = 30.0;
  params.kd = 0.5;
  params.derivative_filter_s = 1e-3;
  Pid pid(params);
  const double e = 0.25;
  for (int k = 0; k < 100; ++k) {
    EXPECT_NEAR(Update(pid, k * kTs_s, e, 0.0), 2.0 * e + 30.0 * e * k * kTs_s, 1e-12) << k;
  }
}

// D term alone on a unit error step at k = 1 (e_0 = 0): backward Euler of kd s / (1 + tau s)
//   d_k = tau/(tau + Ts) d_{k-1} + kd/(tau + Ts) (e_k - e_{k-1})
// gives d_1 = kd/(tau + Ts), then d_k = d_1 (tau/(tau + Ts))^(k-1): hand values for kd = 0.1,
// tau = Ts = 1 ms are 50, 25, 12.5, ...
TEST(PidTest, FilteredDerivativeIsBackwardEuler) {
  PidParams params;
  params.kd = 0.1;
  params.derivative_filter_s = 1e-3;
  Pid pid(params);
  EXPECT_EQ(Update(pid, 0.0, 0.0, 0.0), 0.0);
  double expected = 50.0;
  for (int k = 1; k < 10; ++k) {
    EXPECT_NEAR(Update(pid, k * kTs_s, 1.0, 0.0), expected, 1e-12) << k;
    expected *= 0.5;
  }
}

// Saturated output with a constant error: without anti-windup the integral grows as ki e t;
// with back-calculation gain Ka it settles where  e = Ka (u - u_sat),  i.e. at
//   x = u_sat + e/Ka - kp e;
// clamping holds it where it was when saturation began.
// For each integrator rule: back-calculation settles where its input e - Ka (u_tent - 1) is 0,
// u_tent = kp e + S + g T ki e the command judged with v = e (g the rule's feedthrough).
TEST(PidTest, AntiWindupBoundsTheIntegral) {
  for (const auto& [rule, g] :
       {std::pair{DifferenceRule::kForwardEuler, 0.0},
        std::pair{DifferenceRule::kBackwardEuler, 1.0}, std::pair{DifferenceRule::kTustin, 0.5}}) {
    PidParams params;
    params.kp = 1.0;
    params.ki = 100.0;
    params.command_min = -1.0;
    params.command_max = 1.0;
    params.integrator = rule;
    const double e = 2.0;

    params.anti_windup = AntiWindup::kNone;
    Pid unbounded(params);
    params.anti_windup = AntiWindup::kBackCalculation;
    params.back_calculation_gain = 0.5;
    Pid back_calculation(params);
    params.anti_windup = AntiWindup::kClamp;
    Pid clamp(params);
    for (int k = 0; k < 5000; ++k) {
      EXPECT_EQ(Update(unbounded, k * kTs_s, e, 0.0), 1.0);
      EXPECT_EQ(Update(back_calculation, k * kTs_s, e, 0.0), 1.0);
      EXPECT_EQ(Update(clamp, k * kTs_s, e, 0.0), 1.0);
    }
    EXPECT_NEAR(unbounded.integral(), 100.0 * e * 5.0, 1e-9);
    EXPECT_NEAR(back_calculation.integral(), 1.0 + e / 0.5 - 1.0 * e - g * kTs_s * 100.0 * e, 1e-9)
        << g;
    EXPECT_EQ(clamp.integral(), 0.0);  // kp e alone already saturates
  }
}

TEST(PidTest, ResetClearsMemoryAndKeepsGains) {
  PidParams params;
  params.kp = 1.0;
  params.ki = 10.0;
  Pid pid(params);
  for (int k = 0; k < 10; ++k) Update(pid, k * kTs_s, 1.0, 0.0);
  pid.Reset();
  EXPECT_EQ(pid.integral(), 0.0);
  EXPECT_EQ(Update(pid, 0.0, 1.0, 0.0), 1.0);
}

TEST(PidTest, RejectsNegativeGainsWithTheFieldName) {
  PidParams params;
  params.kd = -1.0;
  try {
    Pid pid(params);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "kd: must be a finite number >= 0, got -1");
  }
}

constexpr DifferenceRule kRules[] = {DifferenceRule::kForwardEuler, DifferenceRule::kBackwardEuler,
                                     DifferenceRule::kTustin};

// The lab-like gains, unsaturated, with each rule for the integrator and for the D term.
PidParams Unsaturated(DifferenceRule integrator, DifferenceRule derivative) {
  PidParams p;
  p.kp = 2.0;
  p.ki = 30.0;
  p.kd = 0.2;
  p.derivative_filter_s = 2e-3;
  p.command_min = -1e9;
  p.command_max = 1e9;
  p.integrator = integrator;
  p.derivative = derivative;
  return p;
}

// The LTI model of the update gives the controller's own outputs while unsaturated, for every
// pair of rules.
TEST(PidTest, DiscreteModelIsTheUpdate) {
  for (DifferenceRule integrator : kRules) {
    for (DifferenceRule derivative : kRules) {
      const PidParams p = Unsaturated(integrator, derivative);
      Pid pid(p);
      const StateSpace m = DiscretePidModel(p, 1e-3);
      Eigen::VectorXd x = Eigen::VectorXd::Zero(3);
      double worst = 0.0;
      for (int k = 0; k < 200; ++k) {
        const double e = k == 0 ? 0.0 : std::sin(0.05 * k) + 0.3;  // e_0 = 0: both start at rest
        const double r = e, y = 0.0;
        double u = 0.0;
        pid.Update(k * 1e-3, 1e-3, {&r, 1}, {&y, 1}, {&u, 1});
        const double u_model = (m.c * x)(0, 0) + m.d(0, 0) * e;
        x = m.a * x + m.b * e;
        worst = std::max(worst, std::abs(u - u_model));
      }
      EXPECT_LT(worst, 1e-12) << static_cast<int>(integrator) << static_cast<int>(derivative);
    }
  }
}

// Each rule is its substitution for s: the update's pulse transfer function equals
// kp + ki / s_I + kd s_D / (1 + tau_L s_D) with s = (z - 1) / T (forward Euler), (z - 1) / (T z)
// (backward Euler) or (2 / T) (z - 1) / (z + 1) (Tustin), at z = e^(j w T) from 1 rad/s to
// Nyquist.
TEST(PidTest, EachRuleIsItsSubstitutionForS) {
  using Complex = std::complex<double>;
  const double t = 1e-3;
  auto s_of = [t](DifferenceRule rule, Complex z) {
    switch (rule) {
      case DifferenceRule::kForwardEuler:
        return (z - 1.0) / t;
      case DifferenceRule::kBackwardEuler:
        return (z - 1.0) / (t * z);
      case DifferenceRule::kTustin:
        break;
    }
    return 2.0 / t * (z - 1.0) / (z + 1.0);
  };
  for (DifferenceRule integrator : kRules) {
    for (DifferenceRule derivative : kRules) {
      const PidParams p = Unsaturated(integrator, derivative);
      const StateSpace m = DiscretePidModel(p, t);
      for (double w : {1.0, 30.0, 300.0, 1000.0, 3000.0}) {
        const Complex z = std::polar(1.0, w * t);
        const Eigen::MatrixXcd resolvent =
            (z * Eigen::MatrixXcd::Identity(3, 3) - m.a.cast<Complex>()).inverse();
        const Complex model =
            (m.c.cast<Complex>() * resolvent * m.b.cast<Complex>())(0, 0) + m.d(0, 0);
        const Complex si = s_of(integrator, z), sd = s_of(derivative, z);
        const Complex textbook = p.kp + p.ki / si + p.kd * sd / (1.0 + p.derivative_filter_s * sd);
        EXPECT_LT(std::abs(model - textbook), 1e-9 * std::abs(textbook))
            << "w = " << w << ", rules " << static_cast<int>(integrator)
            << static_cast<int>(derivative);
      }
    }
  }
}

// Forward Euler's D term is Simulink's filter state x_f += T (e - x_f) / tau_L,
// D = kd (e - x_f) / tau_L (x_f starting at e_0), written out here step by step.
TEST(PidTest, ForwardEulerDerivativeIsTheFilterStateForm) {
  PidParams p = Unsaturated(DifferenceRule::kForwardEuler, DifferenceRule::kForwardEuler);
  p.kp = 0.0;
  p.ki = 0.0;
  p.derivative_filter_s = 1e-3;
  Pid pid(p);
  double filter = 0.0;
  for (int k = 0; k < 100; ++k) {
    const double e = std::cos(0.2 * k) + 0.1 * k;
    if (k == 0) filter = e;
    const double expected = p.kd * (e - filter) / p.derivative_filter_s;
    filter += kTs_s * (e - filter) / p.derivative_filter_s;
    EXPECT_NEAR(Update(pid, k * kTs_s, e, 0.0), expected, 1e-12 * (1.0 + std::abs(expected))) << k;
  }
}

// A rule that would make the D term unstable at the control period is refused, naming it.
TEST(PidTest, UnstableDerivativeRulesAreRefused) {
  PidParams p = Unsaturated(DifferenceRule::kForwardEuler, DifferenceRule::kForwardEuler);
  p.derivative_filter_s = 0.5e-3;  // pole 1 - T / tau = -1
  EXPECT_THROW(p.Validate(1e-3), std::invalid_argument);
  p.derivative_filter_s = 0.51e-3;
  EXPECT_NO_THROW(p.Validate(1e-3));
  p.derivative = DifferenceRule::kTustin;
  p.derivative_filter_s = 0.0;
  EXPECT_THROW(p.Validate(1e-3), std::invalid_argument);
  p.derivative = DifferenceRule::kBackwardEuler;
  EXPECT_NO_THROW(p.Validate(1e-3));  // backward Euler is stable for any tau_L >= 0
}

}  // namespace
}  // namespace gearsim::controllers
