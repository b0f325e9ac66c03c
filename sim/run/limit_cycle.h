#pragma once
// Limit cycles in the late window of a run: a sustained, regular oscillation of the output, told
// apart from rest, a decaying transient and noise.

#include <string>
#include <vector>

namespace gearsim::sim {

inline constexpr const char* kWindowTooShort = "window too short";
/// The servo's load: half peak-to-peak below this (deg) is rest, not a limit cycle (the study's,
/// the hunting spec's and --verify's threshold).
inline constexpr double kRestAmplitude_deg = 1e-4;

struct LimitCycle {
  bool found = false;
  std::string verdict;          // "limit cycle", or why not: "at rest", "decaying", ...
  double peak_to_peak = 0.0;    // max - min over the window
  double first_harmonic = 0.0;  // amplitude of the component at 1 / period (0 if not found)
  double period_s = 0.0;        // mean time between upward crossings of the mean
  double mean = 0.0;            // the window's mean
  int cycles = 0;               // whole periods seen
};

/// Looks at y(t) for t >= window_start_s. An oscillation counts when its half peak-to-peak is at
/// least min_half_peak_to_peak, it crosses its mean upward (with hysteresis of half the amplitude)
/// at least three times at regular intervals (spread of the periods <= 25 % of their mean), and the
/// last third of the window swings at least 70 % as far as the first third.
LimitCycle DetectLimitCycle(const std::vector<double>& t, const std::vector<double>& y,
                            double window_start_s, double min_half_peak_to_peak);

}  // namespace gearsim::sim
