#include "controllers/transfer_function.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

namespace gearsim::controllers {
namespace {

constexpr double kTs_s = 1e-4;

// Step response y_0, y_1, ... of a discrete model to u_k = 1 for k >= 0, from rest.
std::vector<double> StepResponse(const StateSpace& d, int samples) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(d.order());
  std::vector<double> y;
  for (int k = 0; k < samples; ++k) {
    y.push_back((d.c * x)(0, 0) + d.d(0, 0));
    x = d.a * x + d.b;
  }
  return y;
}

StateSpace Discrete(const TransferFunction& tf, Discretization method, double prewarp = 0.0) {
  tf.Validate();
  return Discretize(Realize(tf), kTs_s, {method, prewarp});
}

// First-order lag 1 / (tau s + 1), tau = 1 ms, T = 0.1 ms. Tustin by hand: with q = T/(2 tau)
// = 0.05, H(z) = q (z + 1) / ((1 + q) z - (1 - q)), so y_k = p y_{k-1} + g (u_k + u_{k-1}) with
// p = 0.95/1.05 and g = 0.05/1.05: y_0 = 0.0476190476, y_1 = 0.1383219955, y_2 = 0.2203865673.
// ZOH: y_k = 1 - e^(-k T / tau) exactly.
TEST(TransferFunctionTest, FirstOrderLagMatchesHandSequences) {
  const TransferFunction lag{{1.0}, {1e-3, 1.0}};
  const auto tustin = StepResponse(Discrete(lag, Discretization::kTustin), 3);
  EXPECT_NEAR(tustin[0], 0.0476190476190476, 1e-15);
  EXPECT_NEAR(tustin[1], 0.1383219954648526, 1e-15);
  EXPECT_NEAR(tustin[2], 0.2203865673253428, 1e-15);
  const auto zoh = StepResponse(Discrete(lag, Discretization::kZoh), 50);
  for (int k = 0; k < 50; ++k) EXPECT_NEAR(zoh[k], -std::expm1(-k * kTs_s / 1e-3), 1e-14) << k;
}

// Pure integrator 1/s: Tustin is the trapezoidal rule (y_k = (k + 1/2) T for a unit step from
// k = 0, the first sample half-weighted), ZOH is the forward sum y_k = k T.
TEST(TransferFunctionTest, IntegratorIsTrapezoidOrForwardSum) {
  const TransferFunction integrator{{1.0}, {1.0, 0.0}};
  const auto tustin = StepResponse(Discrete(integrator, Discretization::kTustin), 100);
  const auto zoh = StepResponse(Discrete(integrator, Discretization::kZoh), 100);
  for (int k = 0; k < 100; ++k) {
    EXPECT_NEAR(tustin[k], (k + 0.5) * kTs_s, 1e-17 * (k + 1)) << k;
    EXPECT_NEAR(zoh[k], k * kTs_s, 1e-17 * (k + 1)) << k;
  }
}

// An integrator and a double pole at 3300 rad/s, at T = 0.1 ms: 1 / (s (1 + s/3300)^2). ZOH is
// exact at the samples, and the continuous step response is
//   y(t) = t - (2/w)(1 - e^(-w t)) + t e^(-w t),  w = 3300.
// Unscaled, the companion matrix holds 1.1e7 next to 1; the frequency-scaled realization keeps
// the samples within 1e-13 relative of the exact response over 2000 steps.
TEST(TransferFunctionTest, IntegratorWithDoublePoleStaysExactUnderZoh) {
  const double w = 3300.0;
  const TransferFunction tf = TransferFunction::FromTimeConstants(1.0, {}, 1, {w, w});
  const auto zoh = StepResponse(Discrete(tf, Discretization::kZoh), 2000);
  for (int k = 0; k < 2000; ++k) {
    const double t = k * kTs_s;
    const double exact = t - (2.0 / w) * -std::expm1(-w * t) + t * std::exp(-w * t);
    EXPECT_NEAR(zoh[k], exact, 1e-13 * std::max(exact, 1e-4)) << k;
  }
}

// Tustin maps s = (2/T)(z - 1)/(z + 1), so on the unit circle H_d(e^(jwT)) = H(j (2/T) tan(wT/2))
// exactly, and with prewarp at w_p: H_d(e^(jwT)) = H(j w_p tan(wT/2) / tan(w_p T/2)). Checked
// on the maglev's C2 = 4200 (1 + s/60)^2 / (s (1 + s/3300)^2) from 1 Hz to 4 kHz.
TEST(TransferFunctionTest, TustinFrequencyResponseIsTheWarpedContinuousOne) {
  const TransferFunction c2 =
      TransferFunction::FromTimeConstants(4200.0, {60.0, 60.0}, 1, {3300.0, 3300.0});
  const StateSpace plain = Discrete(c2, Discretization::kTustin);
  const double prewarp = 2.0 * std::numbers::pi * 1500.0;
  const StateSpace warped = Discrete(c2, Discretization::kTustin, prewarp);
  for (double f : {1.0, 10.0, 60.0, 500.0, 1500.0, 4000.0}) {
    const double w = 2.0 * std::numbers::pi * f;
    const std::complex<double> z = std::polar(1.0, w * kTs_s);
    const std::complex<double> expected(0.0, (2.0 / kTs_s) * std::tan(0.5 * w * kTs_s));
    const std::complex<double> h = c2.At(expected);
    EXPECT_NEAR(std::abs(DiscreteAt(plain, z) - h), 0.0, 1e-11 * std::abs(h)) << f << " Hz";
    const std::complex<double> s_warped(
        0.0, prewarp * std::tan(0.5 * w * kTs_s) / std::tan(0.5 * prewarp * kTs_s));
    const std::complex<double> h_warped = c2.At(s_warped);
    EXPECT_NEAR(std::abs(DiscreteAt(warped, z) - h_warped), 0.0, 1e-11 * std::abs(h_warped)) << f;
  }
  // Prewarping makes 1.5 kHz itself exact.
  const std::complex<double> z = std::polar(1.0, prewarp * kTs_s);
  const std::complex<double> h = c2.At({0.0, prewarp});
  EXPECT_NEAR(std::abs(DiscreteAt(warped, z) - h), 0.0, 1e-11 * std::abs(h));
}

// The lead network C1 = -20 (1 + 0.05 s) / (1 + 0.002 s): both methods keep the DC gain C(0).
TEST(TransferFunctionTest, DiscretizationKeepsTheDcGain) {
  const TransferFunction c1{{-20.0 * 0.05, -20.0}, {0.002, 1.0}};
  EXPECT_EQ(c1.DcGain(), -20.0);
  for (Discretization method : {Discretization::kTustin, Discretization::kZoh}) {
    EXPECT_NEAR(DiscreteAt(Discrete(c1, method), 1.0).real(), -20.0, 1e-12);
  }
}

TEST(TransferFunctionTest, FormsAgree) {
  // (s + 2) / (s^2 + 4 s + 3) from zeros/poles/gain and from time constants.
  const auto zpk = TransferFunction::FromZerosPolesGain({-2.0}, {-1.0, -3.0}, 1.0);
  const auto time_constants = TransferFunction::FromTimeConstants(2.0 / 3.0, {2.0}, 0, {1.0, 3.0});
  for (double w : {0.1, 1.0, 10.0}) {
    const std::complex<double> s(0.0, w);
    EXPECT_NEAR(std::abs(zpk.At(s) - time_constants.At(s)), 0.0, 1e-14);
    EXPECT_NEAR(std::abs(zpk.At(s) - (s + 2.0) / (s * s + 4.0 * s + 3.0)), 0.0, 1e-14);
  }
  // A complex pair multiplies out to a real quadratic: s^2 + 2 s + 5.
  const auto pair = TransferFunction::FromZerosPolesGain({}, {{-1.0, 2.0}, {-1.0, -2.0}}, 5.0);
  ASSERT_EQ(pair.den.size(), 3u);
  EXPECT_NEAR(pair.den[1], 2.0, 1e-15);
  EXPECT_NEAR(pair.den[2], 5.0, 1e-15);
  EXPECT_THROW(TransferFunction::FromZerosPolesGain({}, {{-1.0, 2.0}}, 1.0), std::invalid_argument);
}

// Coefficients equal after normalizing both to a monic denominator.
void ExpectSameFunction(const TransferFunction& a, const TransferFunction& b, double tolerance) {
  ASSERT_EQ(a.den.size(), b.den.size());
  ASSERT_EQ(Trimmed(a.num).size(), Trimmed(b.num).size());
  const double sa = a.den[0], sb = b.den[0];
  for (std::size_t i = 0; i < a.den.size(); ++i) {
    EXPECT_NEAR(a.den[i] / sa, b.den[i] / sb, tolerance * (1.0 + std::abs(b.den[i] / sb))) << i;
  }
  const Polynomial na = Trimmed(a.num), nb = Trimmed(b.num);
  for (std::size_t i = 0; i < na.size(); ++i) {
    EXPECT_NEAR(na[i] / sa, nb[i] / sb, tolerance * (1.0 + std::abs(nb[i] / sb))) << i;
  }
}

// tf -> ss -> tf returns the function; ss -> tf -> ss keeps the frequency response. The maglev
// plant (one unstable pole, three decades apart) and a lead-lag with a feedthrough.
TEST(TransferFunctionTest, StateSpaceRoundTrips) {
  const TransferFunction maglev{{-392.4}, Multiply({1.0, 100.0}, {1.0, 0.5, -62.0425})};
  const TransferFunction lead{{-1.0, -20.0}, {0.002, 1.0}};  // -20 (1 + 0.05 s) / (1 + 0.002 s)
  for (const TransferFunction& tf : {maglev, lead}) {
    const StateSpace ss = Realize(tf);
    const TransferFunction back = ToTransferFunction(ss);
    ExpectSameFunction(back, tf, 1e-12);
    const StateSpace again = Realize(back);
    for (double w : {0.1, 3.0, 70.0, 2000.0}) {
      const std::complex<double> s(0.0, w);
      EXPECT_LT(std::abs(DiscreteAt(again, s) - DiscreteAt(ss, s)), 1e-12 * std::abs(tf.At(s)));
    }
  }
}

// K / (s (s + 1) (s + 2)) in unit feedback: K / (s^3 + 3 s^2 + 2 s + K); series of realizations
// is the product of the functions.
TEST(TransferFunctionTest, FeedbackAndSeries) {
  const double k = 4.0;
  const TransferFunction loop{{k}, Multiply(Multiply({1.0, 0.0}, {1.0, 1.0}), {1.0, 2.0})};
  const TransferFunction closed = Feedback(loop, {{1.0}, {1.0}});
  ExpectSameFunction(closed, {{k}, {1.0, 3.0, 2.0, k}}, 1e-15);
  const TransferFunction lag{{1.0}, {0.5, 1.0}};
  const StateSpace series = Series(Realize(lag), Realize(loop));
  const std::complex<double> s(0.0, 1.7);
  EXPECT_LT(std::abs(DiscreteAt(series, s) - lag.At(s) * loop.At(s)), 1e-12);
}

TEST(TransferFunctionTest, RejectsImproperAndZeroDenominators) {
  try {
    TransferFunction{{1.0, 0.0, 0.0}, {1.0, 1.0}}.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "num: improper transfer function (numerator degree 2 > denominator degree 1); "
                 "a controller must be proper");
  }
  EXPECT_THROW((TransferFunction{{1.0}, {0.0, 0.0}}.Validate()), std::invalid_argument);
  EXPECT_THROW((TransferFunction{{1.0}, {}}.Validate()), std::invalid_argument);
  EXPECT_THROW((TransferFunction{{NAN}, {1.0}}.Validate()), std::invalid_argument);
}

}  // namespace
}  // namespace gearsim::controllers
