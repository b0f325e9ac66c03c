#pragma once
// Describing functions of play in a gear mesh, and harmonic balance: where a loop with one such
// nonlinearity has a limit cycle, at which amplitude and frequency, and whether it attracts.

#include <complex>
#include <functional>
#include <optional>
#include <vector>

namespace gearsim::controllers {

/// Dead zone of half-width delta and slope k: f(x) = k (x - delta sign x) for |x| > delta, else 0
/// (a mesh of stiffness k with play 2 delta, transmitting torque k (x -+ delta) in contact).
/// Its describing function for x = A sin(wt), A > delta (0 for A <= delta), real:
///   N(A) = k (1 - (2/pi) (asin(delta/A) + (delta/A) sqrt(1 - (delta/A)^2))).
double DeadZoneDf(double amplitude, double half_width, double slope);

/// The classic hysteresis backlash of total play 2 delta between a driver x and an inertia-free
/// follower (it moves only when the driver pushes it at a flank), for x = A sin(wt), A > delta:
///   N(A) = (1/pi) (pi/2 + asin(1 - 2 delta/A) + 2 (1 - 2 delta/A) sqrt((delta/A)(1 - delta/A)))
///          - j (4/pi) (delta/A) (1 - delta/A).
/// Unit slope; 0 for A <= delta.
std::complex<double> HysteresisBacklashDf(double amplitude, double half_width);

/// The follower's output of that hysteresis backlash, one sample at a time (for tests and for
/// checking the formula against simulated first harmonics).
class HysteresisBacklash {
 public:
  HysteresisBacklash(double half_width, double initial_output)
      : half_width_(half_width), output_(initial_output) {}
  double Step(double input);

 private:
  double half_width_, output_;
};

/// The first harmonic of one period of samples taken evenly over [0, 2 pi): b1 + j a1 for the
/// signal's sin and cos parts, so that a sine input's describing function is this / amplitude.
std::complex<double> FirstHarmonic(const std::vector<double>& one_period);

/// One solution of 1 = N(A) L(j w) for a real, increasing N (a dead zone): L(j w) real and
/// positive at w, and N(A) = 1 / L(j w).
struct HarmonicBalance {
  double frequency_rad_s = 0.0;
  double amplitude = 0.0;  // of the nonlinearity's input
  double n = 0.0;          // N(A) = 1 / L(j w)
  /// Whether a slightly larger cycle decays and a smaller one grows (the Loeb criterion): with
  /// N increasing in A this holds when d Im L / dw > 0 at the crossing.
  bool stable = false;
};

/// Every crossing of the positive real axis by L(j w) for w in [w_min, w_max] (log-spaced scan
/// with `points` samples, then bisection), each solved for the amplitude on N over (A_min, A_max)
/// by bisection. Crossings whose 1 / L lies outside N's range are left out.
std::vector<HarmonicBalance> SolveHarmonicBalance(
    const std::function<std::complex<double>(double)>& loop,
    const std::function<double(double)>& describing_function, double w_min, double w_max,
    double a_min, double a_max, int points = 4000);

}  // namespace gearsim::controllers
