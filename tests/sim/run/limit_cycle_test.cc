#include "sim/run/limit_cycle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace gearsim::sim {
namespace {

constexpr double kPi = std::numbers::pi;

struct Signal {
  std::vector<double> t, y;
};

template <typename F>
Signal Sampled(double duration_s, double step_s, F&& f) {
  Signal s;
  for (long k = 0; k * step_s <= duration_s; ++k) {
    s.t.push_back(k * step_s);
    s.y.push_back(f(k * step_s));
  }
  return s;
}

TEST(LimitCycleTest, FindsASineInNoise) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.1);
  const double a = 0.02, f = 7.3;
  const Signal s = Sampled(5.0, 1e-3, [&](double t) {
    return 0.87 + a * std::sin(2 * kPi * f * t + 0.4) + a * noise(rng);
  });
  const LimitCycle c = DetectLimitCycle(s.t, s.y, 3.5, 1e-3);
  ASSERT_TRUE(c.found) << c.verdict;
  EXPECT_NEAR(c.period_s, 1.0 / f, 0.005 / f);
  EXPECT_NEAR(c.first_harmonic, a, 0.02 * a);
  EXPECT_GT(c.peak_to_peak, 2 * a);  // the peaks carry the noise too
  EXPECT_LT(c.peak_to_peak, 3 * a);
  EXPECT_NEAR(c.mean, 0.87, 1e-3);
  EXPECT_GE(c.cycles, 9);
}

TEST(LimitCycleTest, ADecayingResponseIsNotOne) {
  const Signal s = Sampled(
      5.0, 1e-3, [](double t) { return std::exp(-(t - 3.0) / 0.4) * std::sin(2 * kPi * 9.0 * t); });
  const LimitCycle c = DetectLimitCycle(s.t, s.y, 3.5, 1e-4);
  EXPECT_FALSE(c.found);
  EXPECT_EQ(c.verdict, "decaying");
}

TEST(LimitCycleTest, RestAndNoiseAreNotOne) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 1.0);
  const Signal rest = Sampled(5.0, 1e-3, [&](double) { return 1.0 + 1e-6 * noise(rng); });
  EXPECT_EQ(DetectLimitCycle(rest.t, rest.y, 3.5, 1e-4).verdict, "at rest");
  const Signal white = Sampled(5.0, 1e-3, [&](double) { return 1e-2 * noise(rng); });
  const LimitCycle c = DetectLimitCycle(white.t, white.y, 3.5, 1e-4);
  EXPECT_FALSE(c.found);
  EXPECT_EQ(c.verdict, "irregular");
}

}  // namespace
}  // namespace gearsim::sim
