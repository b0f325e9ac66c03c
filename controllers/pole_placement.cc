#include "controllers/pole_placement.h"

#include <cmath>
#include <stdexcept>

#include "controllers/linear_analysis.h"
#include "controllers/transfer_function.h"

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

// Coefficients of det(sI - M), highest power first (Faddeev-LeVerrier).
Polynomial Characteristic(const Eigen::MatrixXd& m) {
  const int n = static_cast<int>(m.rows());
  Polynomial c(n + 1, 0.0);
  c[0] = 1.0;
  Eigen::MatrixXd mk = Eigen::MatrixXd::Identity(n, n);
  for (int k = 1; k <= n; ++k) {
    const Eigen::MatrixXd am = m * mk;
    c[k] = -am.trace() / k;
    mk = am + c[k] * Eigen::MatrixXd::Identity(n, n);
  }
  return c;
}

}  // namespace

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

Eigen::RowVectorXd PlaceByCoefficients(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                                       const std::vector<std::complex<double>>& poles) {
  DemandPlaceable(a, b, poles);
  const int n = static_cast<int>(a.rows());
  const Polynomial phi = DesiredPolynomial(poles);
  // det(sI - A + B K) = char(A) + sum_j K_j g_j(s): affine in K, so column j of the system is
  // char(A - B e_j^T) - char(A).
  const Polynomial base = Characteristic(a);
  Eigen::MatrixXd m(n, n);
  Eigen::VectorXd rhs(n);
  for (int j = 0; j < n; ++j) {
    Eigen::RowVectorXd unit = Eigen::RowVectorXd::Zero(n);
    unit[j] = 1.0;
    const Polynomial shifted = Characteristic(a - b * unit);
    for (int i = 0; i < n; ++i) m(i, j) = shifted[i + 1] - base[i + 1];
  }
  for (int i = 0; i < n; ++i) rhs[i] = phi[i + 1] - base[i + 1];
  return m.colPivHouseholderQr().solve(rhs).transpose();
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

}  // namespace gearsim::controllers
