#pragma once

#include <cstdint>
#include <random>

#include "sim/core/units.h"

namespace gearsim::models {

/// The lab's potentiometer, 5 V per 176 deg of load angle, in V/rad (1.627721...).
inline constexpr double kLabPotentiometerGain_V_per_rad = RadToDeg(1.0) * 5.0 / 176.0;

struct PotentiometerParams {
  /// K_T, volts per rad of load angle seen through the sensor gear.
  double gain_V_per_rad = kLabPotentiometerGain_V_per_rad;
  int adc_bits = 0;          // 0 = no quantization
  double adc_range_V = 5.0;  // the ADC spans [-range, +range]
  double noise_std_V = 0.0;  // white Gaussian noise per sample
  std::uint64_t seed = 1;
  /// The ADC's step, 2 range / 2^bits in V; 0 without an ADC.
  double adc_step_V() const;
  /// Throws std::invalid_argument naming the field.
  void Validate() const;
};

/// Potentiometer on the sensor gear: v = K_T theta + noise, then optional ADC quantization to
/// 2^bits levels over [-range, range] (saturating). Noise comes from a local seeded generator, so
/// the same seed gives the same samples.
class Potentiometer {
 public:
  explicit Potentiometer(const PotentiometerParams& params);
  /// One sample of the sensor voltage for the given angle (rad, load-angle scale).
  double Sample(double angle_rad);
  const PotentiometerParams& params() const { return params_; }

 private:
  PotentiometerParams params_;
  std::mt19937_64 generator_;
  std::normal_distribution<double> noise_{0.0, 1.0};
};

}  // namespace gearsim::models
