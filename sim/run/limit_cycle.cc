#include "sim/run/limit_cycle.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "sim/core/units.h"

namespace gearsim::sim {
namespace {

double HalfSpan(std::vector<double>::const_iterator begin,
                std::vector<double>::const_iterator end) {
  const auto [lo, hi] = std::minmax_element(begin, end);
  return 0.5 * (*hi - *lo);
}

}  // namespace

LimitCycle DetectLimitCycle(const std::vector<double>& t, const std::vector<double>& y,
                            double window_start_s, double min_half_peak_to_peak) {
  LimitCycle c;
  const std::size_t first =
      static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), window_start_s) - t.begin());
  if (y.size() < first + 12) {
    c.verdict = kWindowTooShort;
    return c;
  }
  const std::vector<double> w(y.begin() + first, y.end());
  const std::vector<double> tw(t.begin() + first, t.end());
  c.mean = std::accumulate(w.begin(), w.end(), 0.0) / w.size();
  c.peak_to_peak = 2.0 * HalfSpan(w.begin(), w.end());
  if (0.5 * c.peak_to_peak < min_half_peak_to_peak) {
    c.verdict = "at rest";
    return c;
  }
  const std::size_t third = w.size() / 3;
  if (HalfSpan(w.end() - third, w.end()) < 0.7 * HalfSpan(w.begin(), w.begin() + third)) {
    c.verdict = "decaying";
    return c;
  }
  // Upward crossings of the mean, counted once the signal has gone below mean - h and then above
  // mean + h; the crossing time is interpolated where it last passed the mean.
  const double h = 0.25 * c.peak_to_peak;
  std::vector<double> crossings;
  bool low = false;
  double last_up = 0.0;
  for (std::size_t i = 1; i < w.size(); ++i) {
    if (w[i - 1] < c.mean && w[i] >= c.mean) {
      last_up = tw[i - 1] + (c.mean - w[i - 1]) / (w[i] - w[i - 1]) * (tw[i] - tw[i - 1]);
    }
    if (w[i] < c.mean - h) low = true;
    if (low && w[i] > c.mean + h) {
      crossings.push_back(last_up);
      low = false;
    }
  }
  if (crossings.size() < 3) {
    c.verdict = "no sustained oscillation";
    return c;
  }
  std::vector<double> periods;
  for (std::size_t i = 1; i < crossings.size(); ++i)
    periods.push_back(crossings[i] - crossings[i - 1]);
  const double mean_period = (crossings.back() - crossings.front()) / periods.size();
  double spread = 0.0;
  for (double p : periods) spread += (p - mean_period) * (p - mean_period);
  spread = std::sqrt(spread / periods.size());
  if (spread > 0.25 * mean_period) {
    c.verdict = "irregular";
    return c;
  }
  c.found = true;
  c.verdict = "limit cycle";
  c.period_s = mean_period;
  c.cycles = static_cast<int>(periods.size());
  // The component at 1 / period over the whole periods between the first and last crossing.
  double sine = 0.0, cosine = 0.0, span = 0.0;
  const double omega = 2.0 * kPi / mean_period;
  for (std::size_t i = 1; i < w.size(); ++i) {
    if (tw[i - 1] < crossings.front() || tw[i] > crossings.back()) continue;
    const double dt = tw[i] - tw[i - 1], value = 0.5 * (w[i] + w[i - 1]) - c.mean;
    const double mid = 0.5 * (tw[i] + tw[i - 1]);
    sine += value * std::sin(omega * mid) * dt;
    cosine += value * std::cos(omega * mid) * dt;
    span += dt;
  }
  c.first_harmonic = 2.0 * std::hypot(sine, cosine) / span;
  return c;
}

}  // namespace gearsim::sim
