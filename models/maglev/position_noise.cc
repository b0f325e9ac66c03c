#include "models/maglev/position_noise.h"

#include <cmath>

#include "sim/core/units.h"

namespace gearsim::models {

PositionNoise::PositionNoise(const PositionNoiseParams& params, double sample_period_s)
    : params_(params), generator_(params.seed) {
  if (params_.kind == PositionNoiseParams::Kind::kBandLimited) {
    const double rc = 1.0 / (2.0 * kPi * params_.cutoff_Hz);
    high_pass_gain_ = rc / (rc + sample_period_s);
  }
}

double PositionNoise::Sample(double time_s) {
  switch (params_.kind) {
    case PositionNoiseParams::Kind::kNone:
      return 0.0;
    case PositionNoiseParams::Kind::kWhite:
      return params_.level_m * normal_(generator_);
    case PositionNoiseParams::Kind::kBandLimited: {
      const double input = params_.level_m * normal_(generator_);
      previous_output_ = high_pass_gain_ * (previous_output_ + input - previous_input_);
      previous_input_ = input;
      return previous_output_;
    }
    case PositionNoiseParams::Kind::kSine:
      return params_.level_m * std::sin(2.0 * kPi * params_.frequency_Hz * time_s);
  }
  return 0.0;
}

}  // namespace gearsim::models
