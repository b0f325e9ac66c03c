#include "controllers/linear_analysis.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "models/maglev/maglev_ball.h"

namespace gearsim::controllers {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// L = K / (s (s + 1)(s + 2)): arg L = -180 deg at w = sqrt(2), where |L| = K/6, so the gain
// margin is 6/K. For K = 1 the gain crossover solves w^2 (w^2 + 1)(w^2 + 4) = 1: w = 0.4457,
// phase margin 180 - 90 - atan(w) - atan(w/2) = 53.41 deg.
TEST(LinearAnalysisTest, MarginsOfTheTextbookThirdOrderLoop) {
  for (double k : {1.0, 2.0, 4.0}) {
    auto loop = [k](double w) {
      const std::complex<double> s(0.0, w);
      return k / (s * (s + 1.0) * (s + 2.0));
    };
    const Margins m = LoopMargins(loop, 1e-3, 1e3);
    ASSERT_EQ(m.phase_crossovers.size(), 1u) << k;
    EXPECT_NEAR(m.phase_crossovers[0].frequency_rad_s, std::sqrt(2.0), 1e-9);
    EXPECT_NEAR(m.phase_crossovers[0].margin, 6.0 / k, 1e-9);
    ASSERT_EQ(m.gain_crossovers.size(), 1u);
  }
  auto unit = [](double w) {
    const std::complex<double> s(0.0, w);
    return 1.0 / (s * (s + 1.0) * (s + 2.0));
  };
  const Margins m = LoopMargins(unit, 1e-3, 1e3);
  const double wc = m.gain_crossovers[0].frequency_rad_s;
  EXPECT_NEAR(wc * wc * (wc * wc + 1.0) * (wc * wc + 4.0), 1.0, 1e-9);
  EXPECT_NEAR(m.gain_crossovers[0].margin,
              std::numbers::pi / 2 - std::atan(wc) - std::atan(wc / 2.0), 1e-9);
  EXPECT_NEAR(m.gain_crossovers[0].margin / kDeg, 53.41, 0.01);
}

TEST(LinearAnalysisTest, RootsAndHurwitzOfKnownPolynomials) {
  auto roots = Roots({1.0, 6.0, 11.0, 6.0});  // (s + 1)(s + 2)(s + 3)
  std::sort(roots.begin(), roots.end(), [](auto a, auto b) { return a.real() < b.real(); });
  EXPECT_NEAR(roots[0].real(), -3.0, 1e-12);
  EXPECT_NEAR(roots[1].real(), -2.0, 1e-12);
  EXPECT_NEAR(roots[2].real(), -1.0, 1e-12);
  EXPECT_TRUE(IsHurwitz({1.0, 6.0, 11.0, 6.0}));
  EXPECT_FALSE(IsHurwitz({1.0, 1.0, 1.0, 6.0}));  // Routh: 1 - 6 < 0 in the first column
  const auto pair = Roots({1.0, 2.0, 5.0});       // -1 +- 2j
  EXPECT_NEAR(std::abs(pair[0].imag()), 2.0, 1e-12);
  EXPECT_NEAR(pair[0].real(), -1.0, 1e-12);
}

// The maglev at its operating point (docs/model.md): open-loop poles, reachability from v, and
// observability with h (full) and with i alone (rank 1: the current's own first-order lag does
// not depend on the ball, so no current record reveals the position).
TEST(LinearAnalysisTest, MaglevStructure) {
  const models::MaglevLinearModel m = models::LinearizeMaglev(models::MaglevParams{});
  const Eigen::Matrix3d& a = m.a;
  const Eigen::Vector3d& b = m.b;
  EXPECT_EQ(NumericalRank(ReachabilityMatrix(a, b)), 3);
  EXPECT_EQ(NumericalRank(ObservabilityMatrix(a, Eigen::RowVector3d(1, 0, 0))), 3);
  EXPECT_EQ(NumericalRank(ObservabilityMatrix(a, Eigen::RowVector3d(0, 0, 1))), 1);
  // det(sI - A) = (s + R/L)(s^2 + (b/m) s - 2g/h_eq)
  const Polynomial den = Multiply({1.0, 100.0}, {1.0, 0.5, -m.a(1, 0)});
  auto poles = Roots(den);
  std::sort(poles.begin(), poles.end(), [](auto x, auto y) { return x.real() < y.real(); });
  EXPECT_NEAR(poles[0].real(), -100.0, 1e-9);
  EXPECT_NEAR(poles[2].real(), 0.5 * (-0.5 + std::sqrt(0.25 + 4.0 * m.a(1, 0))), 1e-9);
}

// Nyquist sign convention: L = 2/(s - 1) has one right-half-plane pole and closes stable
// (pole at -1), so it must encircle -1 once counter-clockwise; L = 0.5/(s - 1) does not
// (closed-loop pole at +0.5); L = 2/(s + 1) is stable with no encirclement.
TEST(LinearAnalysisTest, NyquistCountsEncirclementsOfMinusOne) {
  EXPECT_EQ(NyquistEncirclements({{2.0}, {1.0, -1.0}}), 1);
  EXPECT_EQ(NyquistEncirclements({{0.5}, {1.0, -1.0}}), 0);
  EXPECT_EQ(NyquistEncirclements({{2.0}, {1.0, 1.0}}), 0);
}

// Pure velocity feedback v = -K h' on the maglev: L(s) = K s P(s) with the plant's one
// right-half-plane pole. Closed-loop stability needs N = P = 1 counter-clockwise encirclement;
// the s in L puts L(0) = 0, and for every K tried N != 1 (and the characteristic polynomial keeps
// the negative constant term -2g/h_eq R/L), so velocity feedback alone cannot stabilize it.
TEST(LinearAnalysisTest, VelocityFeedbackCannotStabilizeTheMaglev) {
  const models::MaglevLinearModel m = models::LinearizeMaglev(models::MaglevParams{});
  const Polynomial den = Multiply({1.0, 100.0}, {1.0, 0.5, -m.a(1, 0)});
  const double plant_gain = m.a(1, 2) * m.b[2];  // P(s) = plant_gain / den
  for (double k : {-10.0, -1.0, -0.1, 0.1, 1.0, 10.0}) {
    const TransferFunction loop{{k * plant_gain, 0.0}, den};
    EXPECT_NE(NyquistEncirclements(loop), 1) << k;
    EXPECT_FALSE(IsHurwitz({den[0], den[1], den[2] + k * plant_gain, den[3]})) << k;
  }
}

// The inner loop C1 P (C1 = -20 (1 + 0.05 s)/(1 + 0.002 s)): stable for a scalar gain k in one
// band, the same one tests/sim/run/maglev_loop_test.cc finds with its own Routh code.
TEST(LinearAnalysisTest, StableGainBandOfTheMaglevInnerLoop) {
  const models::MaglevLinearModel m = models::LinearizeMaglev(models::MaglevParams{});
  const Polynomial plant_den = Multiply({1.0, 100.0}, {1.0, 0.5, -m.a(1, 0)});
  const TransferFunction loop{Multiply({-20.0 * 0.05, -20.0}, {m.a(1, 2) * m.b[2]}),
                              Multiply({0.002, 1.0}, plant_den)};
  const auto bands = StableGainBands(loop, 1e-3, 1e4);
  ASSERT_EQ(bands.size(), 1u);
  EXPECT_NEAR(bands[0].low, 0.7906, 1e-4);
  EXPECT_NEAR(bands[0].high, 117.29, 1e-2);
}

}  // namespace
}  // namespace gearsim::controllers
