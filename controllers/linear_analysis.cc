#include "controllers/linear_analysis.h"

#include <algorithm>
#include <cmath>

#include "sim/core/units.h"

namespace gearsim::controllers {
namespace {

// Phase wrapped to (-pi, pi] relative to -pi: distance of arg from -180 deg, in (-pi, pi].
double FromMinus180(std::complex<double> l) {
  double d = std::arg(l) + kPi;
  while (d > kPi) d -= 2.0 * kPi;
  while (d <= -kPi) d += 2.0 * kPi;
  return d;
}

template <typename F>
double Bisect(F f, double lo, double hi) {
  double f_lo = f(lo);
  for (int i = 0; i < 100; ++i) {
    const double mid = std::sqrt(lo * hi);
    const double f_mid = f(mid);
    if ((f_mid > 0.0) == (f_lo > 0.0)) {
      lo = mid;
      f_lo = f_mid;
    } else {
      hi = mid;
    }
  }
  return std::sqrt(lo * hi);
}

}  // namespace

std::vector<std::complex<double>> Roots(const Polynomial& raw) {
  Polynomial p = Trimmed(raw);
  // Exact factors s^k (integrators) give exact roots at 0, not a cluster of rounding.
  std::vector<std::complex<double>> roots;
  while (p.size() > 1 && p.back() == 0.0) {
    p.pop_back();
    roots.emplace_back(0.0, 0.0);
  }
  const int n = static_cast<int>(p.size()) - 1;
  if (n <= 0) return roots;
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) companion(0, i) = -p[i + 1] / p[0];
  for (int i = 1; i < n; ++i) companion(i, i - 1) = 1.0;
  const Eigen::VectorXcd eig = companion.eigenvalues();
  for (int i = 0; i < n; ++i) roots.push_back(eig[i]);
  return roots;
}

bool IsHurwitz(const Polynomial& raw) {
  const Polynomial p = Trimmed(raw);
  const std::size_t n = p.size();
  if (n == 1) return true;
  std::vector<Polynomial> rows(2);
  for (std::size_t i = 0; i < n; ++i) rows[i % 2].push_back(p[i]);
  rows[1].resize(rows[0].size(), 0.0);
  for (std::size_t r = 2; r < n; ++r) {
    const Polynomial& a = rows[r - 2];
    const Polynomial& b = rows[r - 1];
    if (b[0] == 0.0) return false;
    Polynomial next(a.size(), 0.0);
    for (std::size_t i = 0; i + 1 < a.size(); ++i) {
      next[i] = (b[0] * a[i + 1] - a[0] * (i + 1 < b.size() ? b[i + 1] : 0.0)) / b[0];
    }
    rows.push_back(next);
  }
  for (const Polynomial& row : rows) {
    if (!(row[0] * p[0] > 0.0)) return false;
  }
  return true;
}

int NumericalRank(const Eigen::MatrixXd& m, double relative_tolerance) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(m);
  const Eigen::VectorXd s = svd.singularValues();
  if (s.size() == 0 || s[0] == 0.0) return 0;
  int rank = 0;
  for (int i = 0; i < s.size(); ++i) rank += s[i] > relative_tolerance * s[0];
  return rank;
}

Eigen::MatrixXd ReachabilityMatrix(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const int n = static_cast<int>(a.rows());
  Eigen::MatrixXd r(n, n * b.cols());
  Eigen::MatrixXd block = b;
  for (int i = 0; i < n; ++i) {
    r.middleCols(i * b.cols(), b.cols()) = block;
    block = a * block;
  }
  return r;
}

Eigen::MatrixXd ObservabilityMatrix(const Eigen::MatrixXd& a, const Eigen::MatrixXd& c) {
  return ReachabilityMatrix(a.transpose(), c.transpose()).transpose();
}

Margins LoopMargins(const std::function<std::complex<double>(double)>& loop, double w_min,
                    double w_max, int points_per_decade) {
  Margins m;
  const int points = static_cast<int>(std::ceil(std::log10(w_max / w_min) * points_per_decade));
  auto magnitude = [&](double w) { return std::log(std::abs(loop(w))); };
  auto phase = [&](double w) { return FromMinus180(loop(w)); };
  double w_prev = w_min, mag_prev = magnitude(w_min), ph_prev = phase(w_min);
  for (int i = 1; i <= points; ++i) {
    const double w = w_min * std::pow(w_max / w_min, static_cast<double>(i) / points);
    const double mag = magnitude(w), ph = phase(w);
    if ((mag > 0.0) != (mag_prev > 0.0)) {
      const double wc = Bisect(magnitude, w_prev, w);
      m.gain_crossovers.push_back({wc, FromMinus180(loop(wc))});
    }
    // A phase crossing of -180 deg, not the wrap at +180 deg (where the phase jumps by 2 pi).
    if ((ph > 0.0) != (ph_prev > 0.0) && std::abs(ph - ph_prev) < kPi) {
      const double wp = Bisect(phase, w_prev, w);
      m.phase_crossovers.push_back({wp, 1.0 / std::abs(loop(wp))});
    }
    w_prev = w;
    mag_prev = mag;
    ph_prev = ph;
  }
  return m;
}

int NyquistEncirclements(const TransferFunction& loop) {
  // Walk s = j w for w from -W to W, stepping around imaginary-axis poles on small half circles
  // to the right, then close with the large half circle; count the winding of 1 + L around 0.
  const auto poles = Roots(loop.den);
  double scale = 1.0;
  for (const auto& p : poles) scale = std::max(scale, std::abs(p));
  for (const auto& z : Roots(loop.num)) scale = std::max(scale, std::abs(z));
  const double big = 1e4 * scale;
  const double eps = 1e-6 * scale;
  std::vector<std::complex<double>> path;
  const int n = 200000;
  for (int i = 0; i <= n; ++i) {
    // Dense near the origin: w = sinh-spaced from -big to big.
    const double u = -1.0 + 2.0 * i / n;
    const double w = big * std::sinh(12.0 * u) / std::sinh(12.0);
    std::complex<double> s(0.0, w);
    for (const auto& p : poles) {
      if (std::abs(p.real()) < 1e-9 * scale && std::abs(w - p.imag()) < eps) {
        const double theta = std::asin(std::clamp((w - p.imag()) / eps, -1.0, 1.0));
        s = std::complex<double>(0.0, p.imag()) +
            eps * std::complex<double>(std::cos(theta), std::sin(theta));
      }
    }
    path.push_back(s);
  }
  for (int i = 1; i < 400; ++i) {
    const double theta = kPi / 2 - kPi * i / 400.0;
    path.push_back(big * std::complex<double>(std::cos(theta), std::sin(theta)));
  }
  path.push_back(path.front());
  double winding = 0.0;
  std::complex<double> previous = 1.0 + Evaluate(loop.num, path[0]) / Evaluate(loop.den, path[0]);
  for (std::size_t i = 1; i < path.size(); ++i) {
    const std::complex<double> value =
        1.0 + Evaluate(loop.num, path[i]) / Evaluate(loop.den, path[i]);
    winding += std::arg(value / previous);
    previous = value;
  }
  // Along the clockwise contour (up the axis, back round the right half plane) the argument
  // principle gives a winding of 2 pi (P - Z) for 1 + L: exactly the counter-clockwise
  // encirclements N of -1 by L, with Z = P - N.
  return static_cast<int>(std::lround(winding / (2.0 * kPi)));
}

std::vector<GainInterval> StableGainBands(const TransferFunction& loop, double k_min,
                                          double k_max) {
  std::vector<GainInterval> bands;
  auto stable = [&](double k) { return IsHurwitz(Add(loop.den, loop.num, k)); };
  auto edge = [&](double inside, double outside) {
    for (int i = 0; i < 200; ++i) {
      const double mid = std::sqrt(inside * outside);
      (stable(mid) ? inside : outside) = mid;
    }
    return inside;
  };
  const int points = 2000;
  double k_prev = k_min;
  bool s_prev = stable(k_min);
  double start = s_prev ? k_min : 0.0;
  for (int i = 1; i <= points; ++i) {
    const double k = k_min * std::pow(k_max / k_min, static_cast<double>(i) / points);
    const bool s = stable(k);
    if (s && !s_prev) start = edge(k, k_prev);
    if (!s && s_prev) bands.push_back({start, edge(k_prev, k)});
    k_prev = k;
    s_prev = s;
  }
  if (s_prev) bands.push_back({start, k_max});
  return bands;
}

}  // namespace gearsim::controllers
