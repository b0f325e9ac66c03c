#include "models/servo/sensor.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gearsim::models {

void PotentiometerParams::Validate() const {
  if (!(gain_V_per_rad != 0.0) || !std::isfinite(gain_V_per_rad)) {
    throw std::invalid_argument(
        fmt::format("gain_V_per_rad: must be non-zero, got {}", gain_V_per_rad));
  }
  if (adc_bits < 0 || adc_bits > 32) {
    throw std::invalid_argument(fmt::format("adc_bits: must be in [0, 32], got {}", adc_bits));
  }
  if (!(adc_range_V > 0.0)) {
    throw std::invalid_argument(fmt::format("adc_range_V: must be > 0, got {}", adc_range_V));
  }
  if (!(noise_std_V >= 0.0)) {
    throw std::invalid_argument(fmt::format("noise_std_V: must be >= 0, got {}", noise_std_V));
  }
}

Potentiometer::Potentiometer(const PotentiometerParams& params)
    : params_(params), generator_(params.seed) {
  params_.Validate();
}

double PotentiometerParams::adc_step_V() const {
  return adc_bits > 0 ? 2.0 * adc_range_V / std::ldexp(1.0, adc_bits) : 0.0;
}

double Potentiometer::Sample(double angle_rad) {
  double volts = params_.gain_V_per_rad * angle_rad;
  if (params_.noise_std_V > 0.0) volts += params_.noise_std_V * noise_(generator_);
  if (params_.adc_bits > 0) {
    const double lsb = params_.adc_step_V();
    volts = std::clamp(std::round(volts / lsb) * lsb, -params_.adc_range_V, params_.adc_range_V);
  }
  return volts;
}

}  // namespace gearsim::models
