#include "controllers/pole_placement.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "controllers/linear_analysis.h"
#include "controllers/transfer_function.h"
#include "sim/core/units.h"

namespace gearsim::controllers {
namespace {

// phi(s) = prod (s - p_i), real coefficients, highest power first.
Polynomial DesiredPolynomial(const std::vector<std::complex<double>>& poles) {
  return TransferFunction::FromZerosPolesGain({}, poles, 1.0).den;
}

void DemandPlaceable(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                     const std::vector<std::complex<double>>& poles) {
  if (NumericalRank(ReachabilityMatrix(a, b)) < a.rows()) {
    throw std::invalid_argument(
        "poles: the pair (A, B) is not reachable; no gain places every pole");
  }
  if (static_cast<long>(poles.size()) != a.rows()) {
    throw std::invalid_argument("poles: need exactly one per state");
  }
}

// A real matrix with the given eigenvalues: 1x1 blocks for real poles (a repeated real pole
// gets a Jordan block, which keeps (F, G) observable), [[re, im], [-im, re]] for a conjugate pair.
Eigen::MatrixXd RealPoleMatrix(std::vector<std::complex<double>> poles) {
  std::sort(poles.begin(), poles.end(), [](auto x, auto y) {
    return x.real() != y.real() ? x.real() < y.real() : x.imag() > y.imag();
  });
  const int n = static_cast<int>(poles.size());
  Eigen::MatrixXd f = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    const std::complex<double> p = poles[i];
    if (p.imag() == 0.0) {
      f(i, i) = p.real();
      if (i > 0 && poles[i - 1] == p) f(i - 1, i) = 1.0;
      continue;
    }
    if (i + 1 >= n || poles[i + 1] != std::conj(p)) {
      throw std::invalid_argument("poles: complex poles must come in conjugate pairs");
    }
    const double w = std::abs(p.imag());
    f.block<2, 2>(i, i) << p.real(), w, -w, p.real();
    ++i;
  }
  return f;
}

}  // namespace

bool InConjugatePairs(const std::vector<std::complex<double>>& values) {
  for (const std::complex<double>& v : values) {
    if (v.imag() == 0.0) continue;
    if (std::count(values.begin(), values.end(), v) !=
        std::count(values.begin(), values.end(), std::conj(v))) {
      return false;
    }
  }
  return true;
}

Eigen::RowVectorXd PlaceAckermann(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                                  const std::vector<std::complex<double>>& poles) {
  DemandPlaceable(a, b, poles);
  const int n = static_cast<int>(a.rows());
  const Polynomial phi = DesiredPolynomial(poles);
  Eigen::MatrixXd phi_a = Eigen::MatrixXd::Zero(n, n);
  for (double coefficient : phi) phi_a = phi_a * a + coefficient * Eigen::MatrixXd::Identity(n, n);
  Eigen::RowVectorXd last = Eigen::RowVectorXd::Zero(n);
  last[n - 1] = 1.0;
  const Eigen::MatrixXd r = ReachabilityMatrix(a, b);
  return last * r.inverse() * phi_a;
}

SylvesterPlacement PlaceBySylvester(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                                    const std::vector<std::complex<double>>& poles) {
  DemandPlaceable(a, b, poles);
  const int n = static_cast<int>(a.rows());
  const Eigen::MatrixXd f = RealPoleMatrix(poles);
  const Eigen::RowVectorXd g = Eigen::RowVectorXd::Ones(n);
  // vec(A X - X F) = (I (x) A - F^T (x) I) vec(X): singular exactly when A and F share an
  // eigenvalue.
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd m(n * n, n * n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      m.block(i * n, j * n, n, n) = (i == j ? a : Eigen::MatrixXd::Zero(n, n)) - f(j, i) * identity;
    }
  }
  const Eigen::MatrixXd bg = b * g;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(m);
  if (lu.rank() < n * n) {
    throw std::invalid_argument(
        "poles: a requested pole is an open-loop pole; the Sylvester method needs them distinct");
  }
  const Eigen::VectorXd x_vec = lu.solve(Eigen::Map<const Eigen::VectorXd>(bg.data(), n * n));
  const Eigen::MatrixXd x = Eigen::Map<const Eigen::MatrixXd>(x_vec.data(), n, n);
  SylvesterPlacement result;
  result.gain = g * x.inverse();
  // The robustness measure: cond of the closed loop's unit-norm eigenvector matrix (independent
  // of the arbitrary G; infinite for a defective, repeated pole).
  const Eigen::EigenSolver<Eigen::MatrixXd> eigen(a - b * result.gain);
  Eigen::MatrixXcd v = eigen.eigenvectors();
  v.colwise().normalize();
  const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(v);
  const auto& sv = svd.singularValues();
  result.eigenvector_condition = sv[sv.size() - 1] > 0.0 ? sv[0] / sv[sv.size() - 1] : kInfinity;
  return result;
}

double ReferenceGain(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                     const Eigen::RowVectorXd& c, const Eigen::RowVectorXd& k) {
  const Eigen::MatrixXd closed = a - b * k;
  return 1.0 / (-(c * closed.partialPivLu().solve(b))(0, 0));
}

std::vector<std::complex<double>> DominantPoles(double settling_time_s, double damping) {
  const double sigma = 3.0 / settling_time_s;
  const double wd = sigma * std::sqrt(1.0 - damping * damping) / damping;
  return {{-sigma, wd}, {-sigma, -wd}};
}

namespace {

// Ackermann's gain, with the Sylvester method's as a cross-check.
StateFeedbackDesign Place(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                          std::vector<std::complex<double>> poles) {
  StateFeedbackDesign design;
  design.gain = PlaceAckermann(a, b, poles);
  const SylvesterPlacement robust = PlaceBySylvester(a, b, poles);
  design.gain_sylvester = robust.gain;
  design.eigenvector_condition = robust.eigenvector_condition;
  design.poles = std::move(poles);
  return design;
}

// The first poles, then real ones at -(first_extra) sigma, -(first_extra + 1) sigma, ... up to n.
std::vector<std::complex<double>> Completed(std::vector<std::complex<double>> poles, long n,
                                            double sigma, int first_extra) {
  for (int k = first_extra; static_cast<long>(poles.size()) < n; ++k) poles.push_back(-k * sigma);
  return poles;
}

}  // namespace

StateFeedbackDesign DesignFeedforward(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                                      const Eigen::RowVectorXd& c, double settling_time_s,
                                      double damping) {
  const auto dominant = DominantPoles(settling_time_s, damping);
  const double sigma = -dominant[0].real();
  StateFeedbackDesign design = Place(a, b, Completed(dominant, a.rows(), sigma, 3));
  design.reference_gain = ReferenceGain(a, b, c, design.gain);
  return design;
}

StateFeedbackDesign DesignIntegral(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                                   const Eigen::RowVectorXd& c, double settling_time_s,
                                   double damping) {
  const auto dominant = DominantPoles(settling_time_s, damping);
  const double sigma = -dominant[0].real(), wd = dominant[0].imag();
  const long n = a.rows();
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + 1, n + 1);
  augmented.block(0, 1, 1, n) = c;
  augmented.block(1, 1, n, n) = a;
  Eigen::VectorXd b_aug = Eigen::VectorXd::Zero(n + 1);
  b_aug.tail(n) = b;
  const std::vector<std::complex<double>> poles = {
      {-2.0 * sigma, wd}, {-2.0 * sigma, -wd}, {-3.0 * sigma, 0.0}};
  StateFeedbackDesign design = Place(augmented, b_aug, Completed(poles, n + 1, sigma, 4));
  design.integral_gain = design.gain[0];
  design.gain = Eigen::RowVectorXd(design.gain.tail(n));
  design.gain_sylvester = Eigen::RowVectorXd(design.gain_sylvester.tail(n));
  return design;
}

}  // namespace gearsim::controllers
