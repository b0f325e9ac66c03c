#include "controllers/describing_function.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace gearsim::controllers {
namespace {

constexpr double kPi = std::numbers::pi;

// One period of the nonlinearity's output for A sin(theta), evenly sampled.
template <typename F>
std::vector<double> OnePeriod(double amplitude, int samples, F&& nonlinearity) {
  std::vector<double> out;
  for (int i = 0; i < samples; ++i) {
    out.push_back(nonlinearity(amplitude * std::sin(2.0 * kPi * i / samples)));
  }
  return out;
}

TEST(DescribingFunctionTest, DeadZoneMatchesTheFirstHarmonicOfItsOutput) {
  const double delta = 0.3, k = 2.5;
  auto dead_zone = [&](double x) {
    return std::abs(x) <= delta ? 0.0 : k * (x - std::copysign(delta, x));
  };
  for (double a : {0.31, 0.35, 0.5, 1.0, 3.0, 30.0}) {
    const std::complex<double> h = FirstHarmonic(OnePeriod(a, 1 << 16, dead_zone)) / a;
    EXPECT_NEAR(h.real(), DeadZoneDf(a, delta, k), 1e-6 * k) << a;
    EXPECT_NEAR(h.imag(), 0.0, 1e-9) << a;  // single-valued: no phase
  }
  EXPECT_EQ(DeadZoneDf(0.3, delta, k), 0.0);
  EXPECT_NEAR(DeadZoneDf(1e6, delta, k), k, 1e-5);  // large cycles see the bare spring
}

// A contact that is a spring k and a damper d, both acting only outside the gap: for
// x = A sin(wt) its first harmonic is (k + j w d) times the unit dead zone's DF (the damper's
// share has the same contact fraction, a quarter period out of phase). The backlash prediction
// solves the harmonic balance in that factored form.
TEST(DescribingFunctionTest, SpringDamperContactIsTheDeadZoneTimesKPlusJwD) {
  const double delta = 0.3, k = 4.0, d = 0.05, w = 30.0;
  for (double a : {0.32, 0.6, 2.0}) {
    const int samples = 1 << 16;
    std::vector<double> out;
    for (int i = 0; i < samples; ++i) {
      const double theta = 2.0 * kPi * i / samples;
      const double x = a * std::sin(theta), rate = a * w * std::cos(theta);
      out.push_back(std::abs(x) <= delta ? 0.0 : k * (x - std::copysign(delta, x)) + d * rate);
    }
    const std::complex<double> h = FirstHarmonic(out) / a;
    const std::complex<double> n = std::complex<double>(k, w * d) * DeadZoneDf(a, delta, 1.0);
    EXPECT_NEAR(h.real(), n.real(), 1e-4 * k) << a;
    EXPECT_NEAR(h.imag(), n.imag(), 1e-4 * k) << a;
  }
}

TEST(DescribingFunctionTest, HysteresisBacklashMatchesTheFirstHarmonicOfItsOutput) {
  const double delta = 0.2;
  for (double a : {0.25, 0.4, 0.8, 2.0, 10.0}) {
    HysteresisBacklash backlash(delta, 0.0);
    const int samples = 1 << 16;
    for (int i = 0; i < samples; ++i) backlash.Step(a * std::sin(2.0 * kPi * i / samples));
    // The second period: the follower is on its cycle.
    const std::complex<double> h =
        FirstHarmonic(OnePeriod(a, samples, [&](double x) { return backlash.Step(x); })) / a;
    const std::complex<double> n = HysteresisBacklashDf(a, delta);
    EXPECT_NEAR(h.real(), n.real(), 2e-4) << a;
    EXPECT_NEAR(h.imag(), n.imag(), 2e-4) << a;
    EXPECT_LT(n.imag(), 0.0);  // the follower lags
  }
}

// G(s) = K / (s (s + 1) (s + 2)) closed through a dead zone, 1 + N G = 0, i.e. 1 = N L with
// L = -G: G crosses the negative real axis at w = sqrt(2) with G = -K / 6, so N(A) = 6 / K. The
// cycle repels (a dead zone's gain grows with amplitude: a larger cycle sees the unstable loop).
TEST(DescribingFunctionTest, HarmonicBalanceFindsAKnownIntersection) {
  const double gain = 12.0, delta = 0.1, k = 1.0;
  auto loop = [&](double w) {
    const std::complex<double> s(0.0, w);
    return -gain / (s * (s + 1.0) * (s + 2.0));
  };
  const auto solutions = SolveHarmonicBalance(
      loop, [&](double a) { return DeadZoneDf(a, delta, k); }, 1e-2, 1e2, delta, 1e3);
  ASSERT_EQ(solutions.size(), 1u);
  EXPECT_NEAR(solutions[0].frequency_rad_s, std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(solutions[0].n, 6.0 / gain, 1e-9);
  EXPECT_NEAR(DeadZoneDf(solutions[0].amplitude, delta, k), 0.5, 1e-9);
  EXPECT_FALSE(solutions[0].stable);
  // A gain too low for the dead zone's range (N < 1 = k): no intersection.
  const auto none = SolveHarmonicBalance([&](double w) { return loop(w) * 0.4; },
                                         [&](double a) { return DeadZoneDf(a, delta, k); }, 1e-2,
                                         1e2, delta, 1e3);
  EXPECT_TRUE(none.empty());
}

}  // namespace
}  // namespace gearsim::controllers
