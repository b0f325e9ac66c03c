#pragma once

namespace gearsim::models {

/// Additive voltage at the plant input, after the amplifier's saturation.
struct Disturbance {
  enum class Kind { kNone, kConstant, kSine };
  Kind kind = Kind::kNone;
  double volts = 0.0;         // constant level, or sine amplitude
  double start_s = 0.0;       // zero before this time
  double frequency_Hz = 0.0;  // sine only; phase 0 at start_s

  double At(double time_s) const;
};

}  // namespace gearsim::models
