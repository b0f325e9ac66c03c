#include "models/servo/sensor.h"

#include <gtest/gtest.h>

#include <cmath>

#include "models/disturbance.h"

namespace gearsim::models {
namespace {

// 12 bits over +-5 V: LSB = 10 V / 4096 = 2.44140625 mV. Every sample is a whole number of LSBs,
// within half an LSB of the true voltage, and clamped at the range.
TEST(PotentiometerTest, AdcQuantizesToWholeSteps) {
  PotentiometerParams params;
  params.adc_bits = 12;
  Potentiometer pot(params);
  const double lsb = 10.0 / 4096.0;
  for (double angle = -2.0; angle <= 2.0; angle += 0.01237) {
    const double v = pot.Sample(angle);
    const double ideal = params.gain_V_per_rad * angle;
    EXPECT_NEAR(v / lsb, std::round(v / lsb), 1e-9);
    if (std::abs(ideal) < 5.0) {
      EXPECT_LE(std::abs(v - ideal), 0.5 * lsb + 1e-15);
    }
  }
  EXPECT_EQ(pot.Sample(10.0), 5.0);
  EXPECT_EQ(pot.Sample(-10.0), -5.0);
}

// White noise: zero mean and the requested standard deviation (10^5 samples: the estimates are
// within 1 % of sigma with overwhelming probability); the same seed repeats the same samples.
TEST(PotentiometerTest, NoiseHasTheRequestedStatisticsAndIsSeeded) {
  PotentiometerParams params;
  params.noise_std_V = 0.01;
  params.seed = 42;
  Potentiometer pot(params), again(params);
  double sum = 0.0, sum_sq = 0.0;
  const int n = 100000;
  for (int k = 0; k < n; ++k) {
    const double v = pot.Sample(0.0);
    ASSERT_EQ(v, again.Sample(0.0));
    sum += v;
    sum_sq += v * v;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 0.0, 4.0 * 0.01 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sum_sq / n - mean * mean), 0.01, 1e-4);
}

TEST(DisturbanceTest, ConstantAndSineStartAtTheirTime) {
  const Disturbance constant{Disturbance::Kind::kConstant, 0.5, 1.0, 0.0};
  EXPECT_EQ(constant.At(0.999), 0.0);
  EXPECT_EQ(constant.At(1.0), 0.5);
  const Disturbance sine{Disturbance::Kind::kSine, 0.6, 1.0, 50.0};
  EXPECT_EQ(sine.At(0.5), 0.0);
  EXPECT_NEAR(sine.At(1.005), 0.6, 1e-12);  // a quarter period of 50 Hz after the start
}

}  // namespace
}  // namespace gearsim::models
