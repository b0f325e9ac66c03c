#include "controllers/describing_function.h"

#include <cmath>

#include "sim/core/units.h"

namespace gearsim::controllers {

double DeadZoneDf(double amplitude, double half_width, double slope) {
  if (amplitude <= half_width) return 0.0;
  const double r = half_width / amplitude;
  return slope * (1.0 - (2.0 / kPi) * (std::asin(r) + r * std::sqrt(1.0 - r * r)));
}

std::complex<double> HysteresisBacklashDf(double amplitude, double half_width) {
  if (amplitude <= half_width) return 0.0;
  const double r = half_width / amplitude;
  const double pi = kPi;
  const double real =
      (pi / 2.0 + std::asin(1.0 - 2.0 * r) + 2.0 * (1.0 - 2.0 * r) * std::sqrt(r * (1.0 - r))) / pi;
  const double imaginary = -(4.0 / pi) * r * (1.0 - r);
  return {real, imaginary};
}

double HysteresisBacklash::Step(double input) {
  if (input - output_ > half_width_) output_ = input - half_width_;
  if (input - output_ < -half_width_) output_ = input + half_width_;
  return output_;
}

std::complex<double> FirstHarmonic(const std::vector<double>& one_period) {
  const double n = static_cast<double>(one_period.size());
  double sine = 0.0, cosine = 0.0;
  for (std::size_t i = 0; i < one_period.size(); ++i) {
    const double angle = 2.0 * kPi * static_cast<double>(i) / n;
    sine += one_period[i] * std::sin(angle);
    cosine += one_period[i] * std::cos(angle);
  }
  return {2.0 * sine / n, 2.0 * cosine / n};
}

namespace {

// The root of an increasing-or-decreasing f on [lo, hi] where f changes sign, by bisection.
template <typename F>
double Bisect(const F& f, double lo, double hi) {
  double f_lo = f(lo);
  for (int i = 0; i < 200 && hi - lo > 1e-15 * std::abs(hi); ++i) {
    const double mid = 0.5 * (lo + hi);
    const double f_mid = f(mid);
    if ((f_mid < 0.0) == (f_lo < 0.0)) {
      lo = mid;
      f_lo = f_mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

}  // namespace

std::vector<HarmonicBalance> SolveHarmonicBalance(
    const std::function<std::complex<double>(double)>& loop,
    const std::function<double(double)>& describing_function, double w_min, double w_max,
    double a_min, double a_max, int points) {
  std::vector<HarmonicBalance> solutions;
  const double step = std::log(w_max / w_min) / (points - 1);
  auto imaginary = [&](double w) { return loop(w).imag(); };
  double w_prev = w_min, im_prev = imaginary(w_min);
  for (int i = 1; i < points; ++i) {
    const double w = w_min * std::exp(step * i);
    const double im = imaginary(w);
    if ((im < 0.0) != (im_prev < 0.0)) {
      const double crossing = Bisect(imaginary, w_prev, w);
      const double real = loop(crossing).real();
      const double n = 1.0 / real;
      if (real > 0.0 && n > describing_function(a_min) && n < describing_function(a_max)) {
        HarmonicBalance h;
        h.frequency_rad_s = crossing;
        h.n = n;
        h.amplitude = Bisect([&](double a) { return describing_function(a) - n; }, a_min, a_max);
        h.stable = im > im_prev;  // d Im L / dw > 0
        solutions.push_back(h);
      }
    }
    w_prev = w;
    im_prev = im;
  }
  return solutions;
}

}  // namespace gearsim::controllers
