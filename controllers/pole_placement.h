#pragma once
// State-feedback design for single-input systems: K such that eig(A - B K) are given poles.

#include <Eigen/Dense>
#include <complex>
#include <vector>

namespace gearsim::controllers {

/// Ackermann's formula  K = [0 ... 0 1] R^-1 phi(A),  R = [B, A B, ..., A^(n-1) B], phi the
/// desired characteristic polynomial. Complex poles must come in conjugate pairs.
/// Throws std::invalid_argument if (A, B) is not reachable (rank by SVD).
Eigen::RowVectorXd PlaceAckermann(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                                  const std::vector<std::complex<double>>& poles);

/// The same gain by a second, numerically different route: det(sI - A + B K) is affine in K, so
/// matching its coefficients with phi's is a linear system, solved with a column-pivoting QR and
/// no inverse of the reachability matrix. For a single input the gain is unique, so the two
/// methods must agree; they cross-check each other.
Eigen::RowVectorXd PlaceByCoefficients(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                                       const std::vector<std::complex<double>>& poles);

/// Nbar = 1 / (-C (A - B K)^-1 B): the reference gain that makes the DC gain from r to y one.
double ReferenceGain(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                     const Eigen::RowVectorXd& c, const Eigen::RowVectorXd& k);

/// Dominant poles from a settling time and damping (SPEC.md): sigma = 3 / t_s,
/// p = -sigma +- j sigma sqrt(1 - xi^2) / xi.
std::vector<std::complex<double>> DominantPoles(double settling_time_s, double damping);

}  // namespace gearsim::controllers
