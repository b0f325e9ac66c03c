#include "controllers/pid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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
TEST(PidTest, AntiWindupBoundsTheIntegral) {
  PidParams params;
  params.kp = 1.0;
  params.ki = 100.0;
  params.command_min = -1.0;
  params.command_max = 1.0;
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
  EXPECT_NEAR(back_calculation.integral(), 1.0 + e / 0.5 - 1.0 * e, 1e-9);
  EXPECT_EQ(clamp.integral(), 0.0);  // kp e alone already saturates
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

// The LTI model of the update gives the controller's own outputs while unsaturated.
TEST(PidTest, DiscreteModelIsTheUpdate) {
  PidParams p;
  p.kp = 2.0;
  p.ki = 30.0;
  p.kd = 0.2;
  p.derivative_filter_s = 2e-3;
  p.command_min = -1e9;
  p.command_max = 1e9;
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
  EXPECT_LT(worst, 1e-12);
}

}  // namespace
}  // namespace gearsim::controllers
