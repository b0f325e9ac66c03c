#include "sim/run/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace gearsim::sim {
namespace {

constexpr double kDt_s = 1e-4;

struct Series {
  std::vector<double> t, y, u, i;
};

// y(t) = f(t - 1) after a step at t = 1 s of size 1 from 0; u = 10 for the first 50 ms, 0 after.
template <typename Response>
Series Make(Response f, double end_s = 6.0) {
  Series s;
  for (int k = 0; k <= std::lround(end_s / kDt_s); ++k) {
    const double t = k * kDt_s;
    s.t.push_back(t);
    s.y.push_back(t < 1.0 ? 0.0 : f(t - 1.0));
    s.u.push_back(t >= 1.0 && t < 1.05 ? 10.0 : 0.0);
    s.i.push_back(t >= 1.0 && t < 1.05 ? -3.0 : 0.5);
  }
  return s;
}

Metrics Compute(const Series& s, const MetricsConfig& config) {
  StepResponse r{s.t, s.y, s.u, s.i, 1.0, 0.0, 1.0, -5.0, 5.0};
  Metrics m = ComputeMetrics(r, config);
  JudgeMetrics(m, config.specs, UnitsOf(PlantKind::kServo));
  return m;
}

// First order y = 1 - e^(-t/tau): rise time tau ln 9, settling to +-2 % at tau ln 50,
// IAE = tau, ISE = tau / 2, ITAE = tau^2, no overshoot. Sampling costs at most one step.
TEST(MetricsTest, FirstOrderResponseHasItsClosedForms) {
  const double tau = 0.1;
  const Series s = Make([&](double t) { return -std::expm1(-t / tau); });
  MetricsConfig config;
  config.settling_band_pct = 2.0;
  const Metrics m = Compute(s, config);
  ASSERT_TRUE(m.rise_time_s && m.settling_time_s);
  EXPECT_NEAR(*m.rise_time_s, tau * std::log(9.0), kDt_s);
  EXPECT_NEAR(*m.settling_time_s, tau * std::log(50.0), kDt_s);
  EXPECT_EQ(m.overshoot_pct, 0.0);
  EXPECT_NEAR(m.iae, tau, 1e-3 * tau);
  EXPECT_NEAR(m.ise, tau / 2, 1e-3 * tau);
  EXPECT_NEAR(m.itae, tau * tau, 2e-3 * tau * tau);
  EXPECT_NEAR(m.steady_state_error, 0.0, 1e-12);
  EXPECT_NEAR(m.saturation_time_s, 0.05, 1.5 * kDt_s);
  EXPECT_NEAR(m.control_energy_V2_s, 100.0 * 0.05, 100.0 * 1.5 * kDt_s);
  EXPECT_EQ(m.peak_current_A, 3.0);
}

// Second order, zeta = 0.3, wn = 20: overshoot exp(-pi zeta / sqrt(1 - zeta^2)) = 37.23 %.
TEST(MetricsTest, UnderdampedOvershootMatchesTheFormula) {
  const double zeta = 0.3, wn = 20.0, wd = wn * std::sqrt(1 - zeta * zeta);
  const Series s = Make([&](double t) {
    return 1.0 - std::exp(-zeta * wn * t) *
                     (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t));
  });
  MetricsConfig config;
  config.settling_band = 0.05;
  config.specs.overshoot_pct = 30.0;
  config.specs.settling_time_s = 1.0;
  const Metrics m = Compute(s, config);
  const double expected = 100.0 * std::exp(-std::numbers::pi * zeta / std::sqrt(1 - zeta * zeta));
  EXPECT_NEAR(m.overshoot_pct, expected, 1e-3);
  // The envelope e^(-zeta wn t) / sqrt(1 - zeta^2) leaves the 5 % band by 0.52 s.
  ASSERT_TRUE(m.settling_time_s);
  EXPECT_LT(*m.settling_time_s, 0.52);
  EXPECT_GT(*m.settling_time_s, 0.3);
  ASSERT_EQ(m.checks.size(), 2u);
  EXPECT_EQ(m.checks[0].name, "settling_time_s");
  EXPECT_TRUE(m.checks[0].passed);
  EXPECT_EQ(m.checks[1].name, "overshoot_pct");
  EXPECT_FALSE(m.checks[1].passed);  // 37 % > 30 %
  EXPECT_FALSE(m.passed);
}

TEST(MetricsTest, NeverSettlingIsReportedAsNotReached) {
  const Series s = Make([](double t) { return 1.0 + 0.1 * std::sin(50.0 * t); });
  MetricsConfig config;
  config.settling_band_pct = 1.0;
  config.specs.settling_time_s = 0.3;
  const Metrics m = Compute(s, config);
  EXPECT_FALSE(m.settling_time_s.has_value());
  EXPECT_FALSE(m.passed);
}

// 2 + 0.3 sin(2 pi 50 t + 0.7) + 1.0 sin(2 pi 1000 t), sampled at 10 kHz: over whole periods of
// 50 Hz the other tone and the offset are orthogonal to the 50 Hz bin, so the estimate is exact
// to rounding; likewise for the 1 kHz tone.
TEST(MetricsTest, ToneAmplitudeIsolatesOneFrequency) {
  std::vector<double> t, y;
  for (int k = 0; k <= 5000; ++k) {
    t.push_back(k * 1e-4);
    y.push_back(2.0 + 0.3 * std::sin(2.0 * std::numbers::pi * 50.0 * t.back() + 0.7) +
                std::sin(2.0 * std::numbers::pi * 1000.0 * t.back()));
  }
  const auto a50 = ToneAmplitude(t, y, 50.0, 0.2);
  const auto a1000 = ToneAmplitude(t, y, 1000.0, 0.2);
  ASSERT_TRUE(a50 && a1000);
  EXPECT_NEAR(*a50, 0.3, 1e-12);
  EXPECT_NEAR(*a1000, 1.0, 1e-12);
  EXPECT_FALSE(ToneAmplitude(t, y, 2.0, 0.2));     // not one period in the window
  EXPECT_FALSE(ToneAmplitude(t, y, 4000.0, 0.2));  // under 4 samples per period
}

// A response that reaches the reference to round-off (a peak 4e-16 past it, an error of 3e-13
// left) has no overshoot and no error: below the resolution 1e-9 of the step both are 0, and a
// scene that asks keeps the raw values. A real overshoot (1e-6 of the step) and error stay.
TEST(MetricsTest, ValuesBelowTheResolutionAreZero) {
  auto ends = [](double peak, double final) {
    return [=](double t) { return t < 0.5 ? 1.0 + peak : 1.0 - final; };
  };
  MetricsConfig config;
  config.settling_band_pct = 2.0;
  config.record_raw_values = true;
  const Metrics round_off = Compute(Make(ends(4e-16, 3e-13)), config);
  EXPECT_EQ(round_off.resolution, 1e-9);
  EXPECT_EQ(round_off.overshoot_pct, 0.0);
  EXPECT_EQ(round_off.steady_state_error, 0.0);
  EXPECT_FALSE(std::signbit(round_off.steady_state_error));
  ASSERT_TRUE(round_off.raw_overshoot_pct && round_off.raw_steady_state_error);
  EXPECT_NEAR(*round_off.raw_overshoot_pct, 4e-14, 5e-15);  // 1 + 4e-16 is 1 + 1 ulp
  EXPECT_NEAR(*round_off.raw_steady_state_error, 3e-13, 1e-14);
  const Metrics real = Compute(Make(ends(1e-6, 2e-6)), config);
  EXPECT_NEAR(real.overshoot_pct, 1e-4, 1e-12);
  EXPECT_NEAR(real.steady_state_error, 2e-6, 1e-12);
  config.resolution_of_step = 0.0;  // no rounding
  config.record_raw_values = false;
  const Metrics unrounded = Compute(Make(ends(4e-16, 3e-13)), config);
  EXPECT_GT(unrounded.overshoot_pct, 0.0);
  EXPECT_NEAR(unrounded.steady_state_error, 3e-13, 1e-14);
  EXPECT_FALSE(unrounded.raw_overshoot_pct);
}

// An ADC's quantum is the resolution when it is coarser: an error of half an LSB is 0, of two
// LSB is kept.
TEST(MetricsTest, TheSensorsQuantumBoundsTheResolution) {
  const double lsb = 1e-3;
  EXPECT_EQ(Resolution(MetricsConfig{}, 1.0, 0.01, lsb), lsb);
  EXPECT_EQ(Resolution(MetricsConfig{}, -2.0, 0.01, 0.0), 2e-9);
  EXPECT_DOUBLE_EQ(Resolution(MetricsConfig{}, 0.0, 0.01, 0.0), 1e-11);  // no step: the band's
  double overshoot = 0.04, error = 0.5 * lsb;  // 0.04 % of 1 is 4e-4 < 1e-3
  ZeroBelowResolution(lsb, 1.0, overshoot, error);
  EXPECT_EQ(overshoot, 0.0);
  EXPECT_EQ(error, 0.0);
  overshoot = 0.2;
  error = -2.0 * lsb;
  ZeroBelowResolution(lsb, 1.0, overshoot, error);
  EXPECT_EQ(overshoot, 0.2);
  EXPECT_EQ(error, -2.0 * lsb);
}

}  // namespace
}  // namespace gearsim::sim
