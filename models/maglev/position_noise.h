#pragma once

#include <cstdint>
#include <random>

namespace gearsim::models {

/// Additive noise on a position measurement, sampled once per control step; seeded, so the same
/// seed gives the same samples.
struct PositionNoiseParams {
  enum class Kind {
    kNone,
    kWhite,        // Gaussian, standard deviation `level_m`, every sample independent
    kBandLimited,  // the same white noise through a first-order high-pass at `cutoff_Hz`:
                   // measurement noise that lives above the cutoff
    kSine,         // level_m sin(2 pi f t): a single tone, to measure its attenuation
  };
  Kind kind = Kind::kNone;
  double level_m = 0.0;       // standard deviation (white, band-limited) or amplitude (sine)
  double frequency_Hz = 0.0;  // sine
  double cutoff_Hz = 0.0;     // band-limited
  std::uint64_t seed = 1;
};

class PositionNoise {
 public:
  PositionNoise(const PositionNoiseParams& params, double sample_period_s);
  /// The noise at sample time t (call once per sample, in order).
  double Sample(double time_s);

 private:
  PositionNoiseParams params_;
  std::mt19937_64 generator_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  double high_pass_gain_ = 0.0;  // y_k = a (y_{k-1} + x_k - x_{k-1}), a = RC / (RC + T)
  double previous_input_ = 0.0;
  double previous_output_ = 0.0;
};

}  // namespace gearsim::models
