#include "controllers/pole_placement.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "models/maglev/maglev_ball.h"
#include "models/servo/servo_linear_model.h"

namespace gearsim::controllers {
namespace {

// Every requested pole is an eigenvalue of A - B K, to 1e-9 relative.
void ExpectPolesPlaced(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                       const Eigen::RowVectorXd& k,
                       const std::vector<std::complex<double>>& poles) {
  const Eigen::VectorXcd eig = (a - b * k).eigenvalues();
  for (const auto& p : poles) {
    double nearest = INFINITY;
    for (int i = 0; i < eig.size(); ++i) nearest = std::min(nearest, std::abs(eig[i] - p));
    EXPECT_LT(nearest, 1e-9 * std::abs(p)) << p;
  }
}

// Both methods place the poles and agree with each other; returns Ackermann's gain.
Eigen::RowVectorXd PlaceBothWays(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                                 const std::vector<std::complex<double>>& poles) {
  const Eigen::RowVectorXd k1 = PlaceAckermann(a, b, poles);
  const SylvesterPlacement robust = PlaceBySylvester(a, b, poles);
  const Eigen::RowVectorXd& k2 = robust.gain;
  EXPECT_GE(robust.eigenvector_condition, 1.0);
  ExpectPolesPlaced(a, b, k1, poles);
  ExpectPolesPlaced(a, b, k2, poles);
  EXPECT_LT((k1 - k2).norm(), 1e-9 * k1.norm());
  return k1;
}

// The feedforward design of docs/model.md on the servo: xi = 0.6, sigma = 3 / 0.15 s = 20 1/s, so
// p = -20 +- j 26.67. Ackermann and the Sylvester method give the same K; Nbar makes the DC gain
// from r (sensor volts) to y one.
TEST(PolePlacementTest, ServoFeedforwardDesign) {
  const models::ServoLinearModel m = models::LinearizeServo(models::ServoParams{});
  Eigen::Matrix2d a;
  a << 0.0, 1.0, 0.0, m.a_per_s;
  const Eigen::Vector2d b(0.0, m.b_rad_per_V_s2);
  const Eigen::RowVector2d c(m.sensor_gain_V_per_rad, 0.0);
  const auto poles = DominantPoles(0.15, 0.6);
  EXPECT_NEAR(poles[0].imag(), 20.0 * 0.8 / 0.6, 1e-12);
  const Eigen::RowVectorXd k1 = PlaceBothWays(a, b, poles);
  // Closed form for this companion-like plant: K = [w_n^2 / b, (2 sigma + a) / b].
  const double wn2 = std::norm(poles[0]);
  EXPECT_NEAR(k1[0], wn2 / m.b_rad_per_V_s2, 1e-9 * std::abs(k1[0]));
  EXPECT_NEAR(k1[1], (40.0 + m.a_per_s) / m.b_rad_per_V_s2, 1e-9 * std::abs(k1[1]));
  const double nbar = ReferenceGain(a, b, c, k1);
  const Eigen::MatrixXd closed = a - b * k1;
  EXPECT_NEAR(-(c * closed.inverse() * b)(0, 0) * nbar, 1.0, 1e-12);
}

// Integral state feedback: z = [x_I, theta, w], x_I' = y - r; poles -2 sigma +- j w_d, -3 sigma.
TEST(PolePlacementTest, ServoIntegralDesign) {
  const models::ServoLinearModel m = models::LinearizeServo(models::ServoParams{});
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  a(0, 1) = m.sensor_gain_V_per_rad;
  a(1, 2) = 1.0;
  a(2, 2) = m.a_per_s;
  const Eigen::Vector3d b(0.0, 0.0, m.b_rad_per_V_s2);
  const double sigma = 20.0, wd = 20.0 * 0.8 / 0.6;
  const std::vector<std::complex<double>> poles = {
      {-2 * sigma, wd}, {-2 * sigma, -wd}, {-3 * sigma, 0.0}};
  PlaceBothWays(a, b, poles);
}

TEST(PolePlacementTest, MaglevThreeStates) {
  const models::MaglevLinearModel m = models::LinearizeMaglev(models::MaglevParams{});
  const Eigen::Matrix3d& a = m.a;
  const Eigen::Vector3d& b = m.b;
  const std::vector<std::complex<double>> poles = {{-30.0, 30.0}, {-30.0, -30.0}, {-150.0, 0.0}};
  PlaceBothWays(a, b, poles);
}

// A repeated real pole needs a Jordan block in the Sylvester method's F; the gain still matches
// Ackermann's and the closed loop has the double pole.
TEST(PolePlacementTest, RepeatedRealPole) {
  const models::ServoLinearModel m = models::LinearizeServo(models::ServoParams{});
  Eigen::Matrix2d a;
  a << 0.0, 1.0, 0.0, m.a_per_s;
  const Eigen::Vector2d b(0.0, m.b_rad_per_V_s2);
  const std::vector<std::complex<double>> poles = {{-30.0, 0.0}, {-30.0, 0.0}};
  const Eigen::RowVectorXd k = PlaceBySylvester(a, b, poles).gain;
  EXPECT_LT((k - PlaceAckermann(a, b, poles)).norm(), 1e-9 * k.norm());
  // det(sI - A + B K) = s^2 + (b k2 - a) s + b k1 = (s + 30)^2.
  EXPECT_NEAR(m.b_rad_per_V_s2 * k[0], 900.0, 1e-9 * 900.0);
  EXPECT_NEAR(m.b_rad_per_V_s2 * k[1] - m.a_per_s, 60.0, 1e-9 * 60.0);
}

TEST(PolePlacementTest, SylvesterRefusesAnOpenLoopPole) {
  Eigen::Matrix2d a;
  a << 0.0, 1.0, 0.0, -3.0;
  const Eigen::Vector2d b(0.0, 1.0);
  EXPECT_THROW(PlaceBySylvester(a, b, {{0.0, 0.0}, {-5.0, 0.0}}), std::invalid_argument);
}

TEST(PolePlacementTest, RefusesAnUnreachablePair) {
  Eigen::Matrix2d a;
  a << -1.0, 0.0, 0.0, -2.0;
  const Eigen::Vector2d b(1.0, 0.0);  // the second mode is untouched
  EXPECT_THROW(PlaceAckermann(a, b, {{-3.0, 0.0}, {-4.0, 0.0}}), std::invalid_argument);
}

}  // namespace
}  // namespace gearsim::controllers
