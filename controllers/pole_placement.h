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

/// The eigenvector (Sylvester-equation) method, the basis of robust pole assignment: with F a
/// real matrix whose eigenvalues are the poles and G a row making (F, G) observable, solve
/// A X - X F = B G; then K = G X^-1 and (A - B K) X = X F. No reachability matrix is inverted.
/// Reported with it: cond(V) of the closed loop's unit-norm eigenvectors, which bounds how far the
/// poles move under a perturbation of A - B K (Bauer-Fike), the measure robust placement
/// minimizes. For a single input K is unique, so this and Ackermann must agree: they cross-check
/// each other, and cond(V) says how sensitive that unique loop is.
struct SylvesterPlacement {
  Eigen::RowVectorXd gain;
  double eigenvector_condition = 0.0;  // cond(V), 2-norm
};
SylvesterPlacement PlaceBySylvester(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                                    const std::vector<std::complex<double>>& poles);

/// Whether every complex value has its conjugate beside it, as often as itself (the roots of a
/// real polynomial); real values pass as they are.
bool InConjugatePairs(const std::vector<std::complex<double>>& values);

/// Nbar = 1 / (-C (A - B K)^-1 B): the reference gain that makes the DC gain from r to y one.
double ReferenceGain(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                     const Eigen::RowVectorXd& c, const Eigen::RowVectorXd& k);

/// The damping of the dominant poles when a design does not say (the lab's xi).
inline constexpr double kDefaultDominantDamping = 0.6;
/// Observer poles are this many times the slowest closed-loop poles when not given.
inline constexpr double kDefaultObserverSpeedup = 5.0;

/// Dominant poles from a settling time and damping (docs/model.md): sigma = 3 / t_s,
/// p = -sigma +- j sigma sqrt(1 - xi^2) / xi.
std::vector<std::complex<double>> DominantPoles(double settling_time_s, double damping);

/// A state-feedback design from specs on x' = A x + B u, y = C x, with both placement methods.
struct StateFeedbackDesign {
  std::vector<std::complex<double>> poles;  // of the closed loop (augmented with an integrator)
  Eigen::RowVectorXd gain;                  // K by Ackermann (the one used)
  Eigen::RowVectorXd gain_sylvester;        // K by the eigenvector method (cross-check)
  double eigenvector_condition = 0.0;
  double reference_gain = 0.0;  // Nbar (feedforward)
  double integral_gain = 0.0;   // K_I (integral)
};

/// u = -K x + Nbar r with the dominant pair from (t_s, xi); further states get real poles at
/// -3 sigma, -4 sigma, ...
StateFeedbackDesign DesignFeedforward(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                                      const Eigen::RowVectorXd& c, double settling_time_s,
                                      double damping);

/// u = -K_I x_I - K x with x_I' = y - r: the augmented state z = [x_I; x] gets the poles
/// -2 sigma +- j w_d and -3 sigma (docs/model.md), further ones at -4 sigma, -5 sigma, ...
StateFeedbackDesign DesignIntegral(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                                   const Eigen::RowVectorXd& c, double settling_time_s,
                                   double damping);

}  // namespace gearsim::controllers
