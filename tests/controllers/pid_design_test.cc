#include "controllers/pid_design.h"

#include <gtest/gtest.h>

#include <complex>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>

#include "models/servo/servo_linear_model.h"

namespace gearsim::controllers {
namespace {

// The frequency method (docs/model.md) on P(s) = K / (s (T s + 1)) (K = 9.3127 rad/(V s), T = 24.8
// ms): w_a = 3 / (0.7 * 0.3) = 14.2857 rad/s, arg P(j w_a) = -90 - atan(w_a T) = -109.52 deg, theta
// = 65 - 180 + 109.52 = -5.48 deg. The design must put the loop's crossover at w_a with a 65 deg
// phase margin: |C P| = 1 and arg(C P) = -115 deg there (an independent check of the formulas, not
// a copy of them).
TEST(PidDesignTest, PlacesCrossoverAndPhaseMargin) {
  const models::ServoLinearModel m = models::LinearizeServo(models::ServoParams{});
  auto plant = [&](double w) {
    const std::complex<double> s(0.0, w);
    return m.numerator / (s * (m.denominator[0] * s + m.denominator[1]));
  };
  PidDesignSpec spec;
  spec.settling_time_s = 0.3;
  spec.damping = 0.7;
  spec.phase_margin_rad = 65.0 * std::numbers::pi / 180.0;
  spec.derivative_ratio = 4.0;
  const PidDesign d = DesignPidFrequencyMethod(plant, spec);
  EXPECT_NEAR(d.crossover_rad_s, 14.285714285714286, 1e-12);
  EXPECT_NEAR(d.plant_phase_rad * 180.0 / std::numbers::pi, -109.51984, 1e-4);
  EXPECT_NEAR(d.theta_rad * 180.0 / std::numbers::pi, -5.48016, 1e-4);
  const std::complex<double> s(0.0, d.crossover_rad_s);
  const std::complex<double> loop = (d.kp + d.ki / s + d.kd * s) * plant(d.crossover_rad_s);
  EXPECT_NEAR(std::abs(loop), 1.0, 1e-12);
  EXPECT_NEAR(std::arg(loop) * 180.0 / std::numbers::pi, 65.0 - 180.0, 1e-9);
  EXPECT_NEAR(d.kd, d.kp * d.kp / (4.0 * d.ki), 1e-15);
}

// The spec conversions against their definitions: a second-order step with the damping from S
// overshoots by S, and the loop w_n^2 / (s (s + 2 xi w_n)) has the phase margin given.
TEST(PidDesignTest, DampingAndPhaseMarginFromOvershoot) {
  for (double overshoot_pct : {1.0, 5.0, 10.0, 37.0}) {
    const double xi = DampingFromOvershoot(overshoot_pct);
    EXPECT_NEAR(100.0 * std::exp(-std::numbers::pi * xi / std::sqrt(1.0 - xi * xi)), overshoot_pct,
                1e-12 * overshoot_pct);
    // Crossover of |w_n^2 / (j w (j w + 2 xi w_n))| = 1 with w_n = 1, by bisection.
    auto magnitude = [&](double w) { return 1.0 / (w * std::hypot(w, 2.0 * xi)); };
    double low = 1e-3, high = 10.0;
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (low + high);
      (magnitude(mid) > 1.0 ? low : high) = mid;
    }
    const double margin = std::numbers::pi / 2.0 - std::atan(low / (2.0 * xi));
    EXPECT_NEAR(PhaseMarginFromDamping(xi), margin, 1e-12);
  }
  // The lab's pair: xi = 0.7 gives the 65 deg it used (65.2).
  EXPECT_NEAR(PhaseMarginFromDamping(0.7) * 180.0 / std::numbers::pi, 65.2, 0.05);
}

// scenes/servo_pid.yaml carries the lab's retuned gains: kp x9, ki x10, kd x4.5 of the design,
// Ka = 3 / (t_r ki) with t_r = 1.8 / w_a. Read them from the file and recompute.
TEST(PidDesignTest, ServoPidSceneHoldsTheLabGains) {
  const models::ServoLinearModel m = models::LinearizeServo(models::ServoParams{});
  auto plant = [&](double w) {
    const std::complex<double> s(0.0, w);
    return m.numerator / (s * (m.denominator[0] * s + m.denominator[1]));
  };
  const PidDesign d =
      DesignPidFrequencyMethod(plant, {0.3, 0.7, 65.0 * std::numbers::pi / 180.0, 4.0});
  std::ifstream in(std::string(GEARSIM_SOURCE_DIR) + "/scenes/servo_pid.yaml");
  ASSERT_TRUE(in);
  std::map<std::string, double> gains;
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::string key;
    double value = 0.0;
    if (words >> key >> value && key.back() == ':') gains[key.substr(0, key.size() - 1)] = value;
  }
  const double ki = 10.0 * d.ki;
  EXPECT_NEAR(gains.at("kp"), 9.0 * d.kp, 1e-12);
  EXPECT_NEAR(gains.at("ki"), ki, 1e-11);
  EXPECT_NEAR(gains.at("kd"), 4.5 * d.kd, 1e-14);
  EXPECT_NEAR(gains.at("back_calculation_gain"), 3.0 / ((1.8 / d.crossover_rad_s) * ki), 1e-14);
  EXPECT_EQ(gains.at("derivative_filter_s"), 1e-3);
}

}  // namespace
}  // namespace gearsim::controllers
