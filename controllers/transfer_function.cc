#include "controllers/transfer_function.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

namespace gearsim::controllers {
namespace {

// prod (s - r_i) with real coefficients (conjugate pairs multiply out to real quadratics).
Polynomial FromRoots(const std::vector<std::complex<double>>& roots) {
  std::vector<std::complex<double>> p = {1.0};
  for (const auto& r : roots) {
    std::vector<std::complex<double>> next(p.size() + 1, 0.0);
    for (std::size_t i = 0; i < p.size(); ++i) {
      next[i] += p[i];
      next[i + 1] -= r * p[i];
    }
    p = next;
  }
  Polynomial real(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double scale = std::max(1.0, std::abs(p[i]));
    if (std::abs(p[i].imag()) > 1e-9 * scale) {
      throw std::invalid_argument("zeros and poles: complex values must come in conjugate pairs");
    }
    real[i] = p[i].real();
  }
  return real;
}

}  // namespace

Polynomial Trimmed(const Polynomial& p) {
  std::size_t first = 0;
  while (first + 1 < p.size() && p[first] == 0.0) ++first;
  return Polynomial(p.begin() + static_cast<long>(first), p.end());
}

std::complex<double> Evaluate(const Polynomial& p, std::complex<double> s) {
  std::complex<double> value = 0.0;
  for (double coefficient : p) value = value * s + coefficient;
  return value;
}

Polynomial Add(const Polynomial& a, const Polynomial& b, double k) {
  Polynomial out(std::max(a.size(), b.size()), 0.0);
  for (std::size_t i = 0; i < a.size(); ++i) out[out.size() - a.size() + i] += a[i];
  for (std::size_t i = 0; i < b.size(); ++i) out[out.size() - b.size() + i] += k * b[i];
  return out;
}

Polynomial Multiply(const Polynomial& a, const Polynomial& b) {
  Polynomial out(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = 0; j < b.size(); ++j) out[i + j] += a[i] * b[j];
  }
  return out;
}

void TransferFunction::Validate() const {
  for (const Polynomial* p : {&num, &den}) {
    for (double c : *p) {
      if (!std::isfinite(c))
        throw std::invalid_argument(fmt::format("coefficient {} is not finite", c));
    }
  }
  const Polynomial d = Trimmed(den);
  if (d.empty() || d[0] == 0.0) {
    throw std::invalid_argument(
        "den: must not be zero; expected coefficients, highest power first");
  }
  if (d.size() - 1 > kMaxOrder) {
    throw std::invalid_argument(
        fmt::format("den: order {} is above the limit of {}; split or reduce the controller",
                    d.size() - 1, kMaxOrder));
  }
  const Polynomial n = Trimmed(num);
  if (n.empty()) throw std::invalid_argument("num: must have at least one coefficient");
  if (n.size() > d.size()) {
    throw std::invalid_argument(fmt::format(
        "num: improper transfer function (numerator degree {} > denominator degree {}); a "
        "controller must be proper",
        n.size() - 1, d.size() - 1));
  }
}

std::complex<double> TransferFunction::At(std::complex<double> s) const {
  return Evaluate(num, s) / Evaluate(den, s);
}

double TransferFunction::DcGain() const {
  const double d0 = den.back();
  if (d0 == 0.0) return num.back() == 0.0 ? NAN : INFINITY;
  return num.back() / d0;
}

TransferFunction TransferFunction::FromZerosPolesGain(
    const std::vector<std::complex<double>>& zeros, const std::vector<std::complex<double>>& poles,
    double gain) {
  Polynomial num = FromRoots(zeros);
  for (double& c : num) c *= gain;
  return {num, FromRoots(poles)};
}

TransferFunction TransferFunction::FromTimeConstants(
    double gain, const std::vector<double>& zero_corners_rad_s, int integrators,
    const std::vector<double>& pole_corners_rad_s) {
  Polynomial num = {gain};
  for (double z : zero_corners_rad_s) {
    if (!(z != 0.0) || !std::isfinite(z)) {
      throw std::invalid_argument(
          fmt::format("zero corner: must be a non-zero frequency, got {}", z));
    }
    num = Multiply(num, {1.0 / z, 1.0});
  }
  Polynomial den = {1.0};
  for (int i = 0; i < integrators; ++i) den = Multiply(den, {1.0, 0.0});
  for (double p : pole_corners_rad_s) {
    if (!(p != 0.0) || !std::isfinite(p)) {
      throw std::invalid_argument(
          fmt::format("pole corner: must be a non-zero frequency, got {}", p));
    }
    den = Multiply(den, {1.0 / p, 1.0});
  }
  return {num, den};
}

TransferFunction operator*(const TransferFunction& a, const TransferFunction& b) {
  return {Multiply(a.num, b.num), Multiply(a.den, b.den)};
}

StateSpace Realize(const TransferFunction& tf) {
  const Polynomial den_raw = Trimmed(tf.den);
  if (den_raw[0] == 0.0 || Trimmed(tf.num).size() > den_raw.size()) {
    throw std::invalid_argument("an improper or zero-denominator function has no realization");
  }
  const int n = static_cast<int>(den_raw.size()) - 1;
  // Monic denominator, numerator padded to the same length.
  Polynomial den(den_raw.size()), num(den_raw.size(), 0.0);
  for (int i = 0; i <= n; ++i) den[i] = den_raw[i] / den_raw[0];
  const Polynomial num_raw = Trimmed(tf.num);
  const std::size_t offset = den.size() - num_raw.size();
  for (std::size_t i = 0; i < num_raw.size(); ++i) num[offset + i] = num_raw[i] / den_raw[0];

  StateSpace ss;
  ss.d = Eigen::MatrixXd::Constant(1, 1, num[0]);
  if (n == 0) {
    ss.a.resize(0, 0);
    ss.b.resize(0, 1);
    ss.c.resize(1, 0);
    return ss;
  }
  // Frequency scale from the lowest non-zero denominator coefficient: den[n - k] multiplies s^k.
  double w0 = 1.0;
  for (int k = 0; k < n; ++k) {
    if (den[n - k] != 0.0) {
      w0 = std::pow(std::abs(den[n - k]), 1.0 / (n - k));
      break;
    }
  }
  // In sigma = s / w0: den_sigma coefficient of sigma^k is den[n - k] / w0^(n - k); the
  // strictly proper numerator (num - d den) scales the same way.
  Eigen::VectorXd a_sigma(n), c_sigma(n);
  for (int k = 0; k < n; ++k) {
    const double scale = std::pow(w0, n - k);
    a_sigma[k] = den[n - k] / scale;
    c_sigma[k] = (num[n - k] - num[0] * den[n - k]) / scale;
  }
  // Controllable canonical form in sigma: x1' = x2, ..., xn' = -sum a_k x_{k+1} + u.
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i + 1 < n; ++i) a(i, i + 1) = 1.0;
  for (int k = 0; k < n; ++k) a(n - 1, k) = -a_sigma[k];
  ss.a = w0 * a;
  ss.b = Eigen::MatrixXd::Zero(n, 1);
  ss.b(n - 1, 0) = w0;
  ss.c = c_sigma.transpose();
  return ss;
}

StateSpace Discretize(const StateSpace& continuous, double period_s,
                      const DiscretizationSpec& spec) {
  const int n = continuous.order();
  StateSpace d;
  if (spec.method == Discretization::kZoh) {
    Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + 1, n + 1);
    augmented.topLeftCorner(n, n) = continuous.a * period_s;
    augmented.topRightCorner(n, 1) = continuous.b * period_s;
    const Eigen::MatrixXd e = augmented.exp();
    d.a = e.topLeftCorner(n, n);
    d.b = e.topRightCorner(n, 1);
    d.c = continuous.c;
    d.d = continuous.d;
    return d;
  }
  const double w = spec.prewarp_rad_s;
  const double alpha = w > 0.0 ? std::tan(0.5 * w * period_s) / w : 0.5 * period_s;
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd m = (identity - alpha * continuous.a).inverse();
  d.a = m * (identity + alpha * continuous.a);
  d.b = m * continuous.b;
  d.c = 2.0 * alpha * continuous.c * m;
  d.d = continuous.d + alpha * continuous.c * m * continuous.b;
  return d;
}

namespace {

Polynomial CharacteristicPolynomial(const Eigen::MatrixXd& m) {
  if (m.rows() == 0) return {1.0};
  const Eigen::VectorXcd eig = m.eigenvalues();
  return FromRoots({eig.data(), eig.data() + eig.size()});
}

}  // namespace

TransferFunction ToTransferFunction(const StateSpace& model) {
  const Polynomial den = CharacteristicPolynomial(model.a);
  const Polynomial shifted = CharacteristicPolynomial(model.a - model.b * model.c);
  Polynomial num = Add(shifted, den, -1.0);
  // Leading terms that cancel to round-off of what cancelled are zeros (the relative degree).
  num[0] = 0.0;  // both monic: the s^n terms cancel exactly
  for (std::size_t i = 1; i < num.size(); ++i) {
    if (std::abs(num[i]) > 1e-10 * (std::abs(shifted[i]) + std::abs(den[i]))) break;
    num[i] = 0.0;
  }
  num = Trimmed(Add(num, den, model.d(0, 0)));
  return {num, den};
}

TransferFunction Feedback(const TransferFunction& forward, const TransferFunction& back) {
  return {Multiply(forward.num, back.den),
          Add(Multiply(forward.den, back.den), Multiply(forward.num, back.num))};
}

StateSpace Series(const StateSpace& first, const StateSpace& second) {
  const int n1 = first.order(), n2 = second.order();
  StateSpace s;
  s.a = Eigen::MatrixXd::Zero(n1 + n2, n1 + n2);
  s.a.topLeftCorner(n1, n1) = first.a;
  s.a.bottomLeftCorner(n2, n1) = second.b * first.c;
  s.a.bottomRightCorner(n2, n2) = second.a;
  s.b = Eigen::MatrixXd(n1 + n2, 1);
  s.b << first.b, second.b * first.d;
  s.c = Eigen::MatrixXd(1, n1 + n2);
  s.c << second.d * first.c, second.c;
  s.d = second.d * first.d;
  return s;
}

StateSpace Parallel(const StateSpace& first, const StateSpace& second) {
  const int n1 = first.order(), n2 = second.order();
  StateSpace s;
  s.a = Eigen::MatrixXd::Zero(n1 + n2, n1 + n2);
  s.a.topLeftCorner(n1, n1) = first.a;
  s.a.bottomRightCorner(n2, n2) = second.a;
  s.b = Eigen::MatrixXd(n1 + n2, 1);
  s.b << first.b, second.b;
  s.c = Eigen::MatrixXd(1, n1 + n2);
  s.c << first.c, second.c;
  s.d = first.d + second.d;
  return s;
}

std::complex<double> DiscreteAt(const StateSpace& s, std::complex<double> z) {
  const int n = s.order();
  if (n == 0) return s.d(0, 0);
  const Eigen::MatrixXcd resolvent =
      (z * Eigen::MatrixXcd::Identity(n, n) - s.a.cast<std::complex<double>>()).inverse();
  return (s.c.cast<std::complex<double>>() * resolvent * s.b.cast<std::complex<double>>())(0, 0) +
         s.d(0, 0);
}

}  // namespace gearsim::controllers
