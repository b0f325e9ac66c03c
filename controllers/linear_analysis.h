#pragma once
// Linear-systems analysis for SISO loops: poles, reachability and observability, gain and phase
// margins (every crossing), Nyquist encirclements and stable gain bands. Eigen only.

#include <complex>
#include <functional>
#include <vector>

#include "controllers/transfer_function.h"

namespace gearsim::controllers {

/// Roots of a polynomial (highest power first), as eigenvalues of its companion matrix.
std::vector<std::complex<double>> Roots(const Polynomial& p);

/// True if every root has a negative real part (Routh-Hurwitz on the coefficients).
bool IsHurwitz(const Polynomial& p);

/// Rank of a matrix by SVD: singular values above tolerance * largest count. The tolerance is
/// relative, default 1e-10 (well above rounding for the small matrices here, far below any
/// physical coupling of the plants).
int NumericalRank(const Eigen::MatrixXd& m, double relative_tolerance = 1e-10);

/// [B, A B, ..., A^(n-1) B] and [C; C A; ...; C A^(n-1)].
Eigen::MatrixXd ReachabilityMatrix(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);
Eigen::MatrixXd ObservabilityMatrix(const Eigen::MatrixXd& a, const Eigen::MatrixXd& c);

struct Crossing {
  double frequency_rad_s = 0.0;
  double margin = 0.0;  // gain margin as a factor (1/|L|) or phase margin in rad
};

/// Margins of the loop L(jw) on [w_min, w_max] (log grid, refined by bisection): every gain
/// crossover (|L| = 1) with its phase margin 180 deg + arg L, and every phase crossover
/// (arg L = -180 deg, mod 360) with its gain margin 1/|L|.
struct Margins {
  std::vector<Crossing> gain_crossovers;   // margin: phase margin, rad
  std::vector<Crossing> phase_crossovers;  // margin: gain margin, factor
};
Margins LoopMargins(const std::function<std::complex<double>(double)>& loop, double w_min,
                    double w_max, int points_per_decade = 400);

/// Net counter-clockwise encirclements of -1 by the Nyquist plot of L(s) = num/den along the
/// imaginary axis (w from -inf to inf), with poles on the axis avoided by small indentations to
/// the right. Closed-loop unstable poles Z = P - N (P: open-loop poles in the right half plane).
int NyquistEncirclements(const TransferFunction& loop);

/// The intervals of k > 0 for which den + k num is Hurwitz, scanned on a log grid over
/// [k_min, k_max] and refined by bisection.
struct GainInterval {
  double low = 0.0, high = 0.0;
};
std::vector<GainInterval> StableGainBands(const TransferFunction& loop, double k_min, double k_max);

}  // namespace gearsim::controllers
