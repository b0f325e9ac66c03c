#pragma once
// Continuous-time SISO transfer functions and their state-space realizations. Pure math (Eigen).

#include <Eigen/Dense>
#include <complex>
#include <vector>

namespace gearsim::controllers {

/// A polynomial in s, highest power first, as control texts write them: {1, 2, 3} = s^2 + 2 s + 3.
using Polynomial = std::vector<double>;

/// H(s) = num(s) / den(s). Proper (deg num <= deg den) once validated.
struct TransferFunction {
  /// The highest denominator order a controller may have: beyond it a realization's coefficients
  /// span more decades than a double resolves, and no bench controller needs more.
  static constexpr std::size_t kMaxOrder = 12;

  Polynomial num;
  Polynomial den;

  /// Throws std::invalid_argument naming the problem: an empty or all-zero denominator, an
  /// improper function, a non-finite coefficient, an order above kMaxOrder.
  void Validate() const;
  std::complex<double> At(std::complex<double> s) const;
  /// H(0); infinite for a pole at the origin.
  double DcGain() const;

  /// K prod(s - z_i) / prod(s - p_i); complex zeros and poles must come in conjugate pairs.
  static TransferFunction FromZerosPolesGain(const std::vector<std::complex<double>>& zeros,
                                             const std::vector<std::complex<double>>& poles,
                                             double gain);
  /// The time-constant form  K prod(1 + s/z_i) / (s^integrators prod(1 + s/p_i)),  corners in
  /// rad/s.
  static TransferFunction FromTimeConstants(double gain,
                                            const std::vector<double>& zero_corners_rad_s,
                                            int integrators,
                                            const std::vector<double>& pole_corners_rad_s);
};

/// Series connection: (a * b)(s) = a(s) b(s).
TransferFunction operator*(const TransferFunction& a, const TransferFunction& b);

Polynomial Multiply(const Polynomial& a, const Polynomial& b);
/// a(s) + k b(s), aligned at the constant term.
Polynomial Add(const Polynomial& a, const Polynomial& b, double k = 1.0);
/// The polynomial without leading zero coefficients (at least one coefficient stays).
Polynomial Trimmed(const Polynomial& p);
/// p(s) by Horner's rule.
std::complex<double> Evaluate(const Polynomial& p, std::complex<double> s);

/// x' = A x + B u, y = C x + D u (SISO: B is n x 1, C is 1 x n, D is 1 x 1). The same struct holds
/// discrete-time models (x_{k+1} = A x_k + B u_k).
struct StateSpace {
  Eigen::MatrixXd a, b, c, d;
  int order() const { return static_cast<int>(a.rows()); }
};

/// Controllable canonical form of the frequency-scaled function: with s = w0 sigma and w0 the
/// natural scale of the denominator (|a_k|^(1/(n-k)) for its lowest non-zero coefficient), the
/// companion matrix in sigma has entries of order 1, and A = w0 A_sigma. This keeps a double
/// pole at 3300 rad/s next to an integrator (C2 of the maglev) as accurate as a single lag.
/// Throws std::invalid_argument for an improper function or a zero denominator.
StateSpace Realize(const TransferFunction& tf);

enum class Discretization {
  kTustin,  // bilinear s = (1/alpha)(z - 1)/(z + 1), alpha = T/2 (or prewarped)
  kZoh,     // exact for a piecewise-constant input: [[Ad, Bd], [0, I]] = exp([[A, B], [0, 0]] T)
};

struct DiscretizationSpec {
  Discretization method = Discretization::kTustin;
  double prewarp_rad_s = 0.0;  // Tustin only: the frequency mapped exactly; 0 = none
};

/// The discrete-time model at period_s. Tustin on the state space:
///   M = (I - alpha A)^-1,  Ad = M (I + alpha A),  Bd = M B,  Cd = 2 alpha C M,
///   Dd = D + alpha C M B,   alpha = T/2, or tan(w T/2)/w when prewarping at w.
StateSpace Discretize(const StateSpace& continuous, double period_s,
                      const DiscretizationSpec& spec);

/// The transfer function of a SISO model: den = det(sI - A), and since
/// C adj(sI - A) B = det(sI - A + B C) - det(sI - A), num = det(sI - A + B C) - den + D den
/// (characteristic polynomials from the eigenvalues). Valid for continuous (s) and discrete (z)
/// models alike.
TransferFunction ToTransferFunction(const StateSpace& model);

/// Negative feedback: G / (1 + G H).
TransferFunction Feedback(const TransferFunction& forward, const TransferFunction& back);

/// `first` then `second` (the output of one drives the other), for continuous or discrete models.
StateSpace Series(const StateSpace& first, const StateSpace& second);
/// The sum of two models driven by the same input: (first + second)(s).
StateSpace Parallel(const StateSpace& first, const StateSpace& second);

/// H(z) of a discrete model at a point z (for checks): C (zI - A)^-1 B + D. For a continuous
/// model the same formula gives H(s) at z = s.
std::complex<double> DiscreteAt(const StateSpace& discrete, std::complex<double> z);

}  // namespace gearsim::controllers
