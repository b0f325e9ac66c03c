#include "models/maglev/maglev_ball.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

namespace gearsim::models {
namespace {

constexpr double kDt_s = 1e-5;

// Advances the ball by `seconds` from physics step `step` (updated) with the voltage it holds.
void Advance(MaglevBall& ball, double seconds, long& step) {
  const long steps = std::lround(seconds / kDt_s);
  for (long k = 0; k < steps; ++k) StepPlant(ball, step++, kDt_s);
}

// docs/model.md numbers: i_eq = V/R = 0.1 A, h_eq = i_eq sqrt(K_m/(m g)) = 0.1 sqrt(10) = 0.316228
// m.
TEST(MaglevBallTest, OperatingPointFollowsFromTheParameters) {
  MaglevParams p;
  const MaglevOperatingPoint op = OperatingPoint(p);
  EXPECT_NEAR(op.current_A, 0.1, 1e-15);
  EXPECT_NEAR(op.gap_m, 0.31622776601683794, 1e-15);
  p.resistance_ohm = 50.0 + 5.0;  // beta = 5
  EXPECT_NEAR(OperatingPoint(p).current_A, 5.0 / 55.0, 1e-15);
}

// v = V held, ball at rest at h_eq: the forces balance, so it stays (the equilibrium is unstable,
// but nothing perturbs it beyond rounding). Observed drift: below 1e-12 m in 0.05 s.
TEST(MaglevBallTest, StaysAtTheOperatingPoint) {
  MaglevBall ball({});
  long step = 0;
  Advance(ball, 0.05, step);
  EXPECT_NEAR(ball.gap_m(), ball.operating_point().gap_m, 1e-10);
  EXPECT_NEAR(ball.current_A(), 0.1, 1e-15);
  EXPECT_TRUE(ball.events().empty());
}

// Nudged along the unstable mode (1 um and lambda um/s) with v = V, so i stays i_eq, the gap
// leaves h_eq as e^(lambda t), lambda the unstable eigenvalue of the A of docs/model.md: with i
// fixed the mechanical part is lambda^2 + (b/m) lambda - 2g/h_eq = 0. (Nudging the position alone
// also excites the -8.1 1/s mode, which biases a short fit by 1 %.) The growth rate over 0.1..0.5 s
// matches to 1e-4 relative; symplectic Euler at 1e-5 s errs by about lambda dt / 2 = 4e-5.
TEST(MaglevBallTest, LeavesTheOperatingPointAtTheUnstablePole) {
  const MaglevParams params;
  const MaglevLinearModel m = LinearizeMaglev(params);
  const Eigen::Matrix3d& a = m.a;
  const double unstable = a.eigenvalues().real().maxCoeff();
  const double b_over_m = 0.5, two_g_over_h = 2.0 * 9.81 / 0.31622776601683794;
  EXPECT_NEAR(unstable, 0.5 * (-b_over_m + std::sqrt(b_over_m * b_over_m + 4.0 * two_g_over_h)),
              1e-12);

  MaglevBall ball(params);
  const double h_eq = ball.operating_point().gap_m;
  ball.SetState(h_eq + 1e-6, unstable * 1e-6, 0.1);
  long step = 0;
  Advance(ball, 0.1, step);
  const double d1 = ball.gap_m() - h_eq;
  Advance(ball, 0.4, step);
  const double d2 = ball.gap_m() - h_eq;
  const double rate = std::log(d2 / d1) / 0.4;
  EXPECT_NEAR(rate, unstable, 1e-4 * unstable);
}

// Finite differences of one Bullet step around the operating point: the step map Phi, and
// A = log(Phi) / dt, against the A of docs/model.md and B. Symplectic Euler with the force held
// over the step biases log(Phi) by about (dt/2) A^2: observed at most 9.6e-4 absolute (A[0][2],
// where -196.2 dt/2 = -9.8e-4) and 6e-4 relative on the non-zero entries; tolerance 2e-3.
TEST(MaglevBallTest, FiniteDifferenceLinearizationIsTheSpecModel) {
  const MaglevParams params;
  const MaglevLinearModel m = LinearizeMaglev(params);
  const MaglevOperatingPoint op = OperatingPoint(params);
  const double x0[3] = {op.gap_m, 0.0, op.current_A};
  const double eps[3] = {1e-7, 1e-6, 1e-7};
  auto step = [&](const double x[3], double volts) {
    MaglevBall ball(params);
    ball.SetState(x[0], x[1], x[2]);
    ball.SetVoltage(volts);
    StepPlant(ball, 0, kDt_s);
    Eigen::Vector3d out(ball.gap_m(), ball.speed_m_s(), ball.current_A());
    return out;
  };
  Eigen::Matrix3d phi;
  for (int j = 0; j < 3; ++j) {
    double plus[3] = {x0[0], x0[1], x0[2]}, minus[3] = {x0[0], x0[1], x0[2]};
    plus[j] += eps[j];
    minus[j] -= eps[j];
    phi.col(j) = (step(plus, op.voltage_V) - step(minus, op.voltage_V)) / (2.0 * eps[j]);
  }
  const Eigen::Vector3d gamma =
      (step(x0, op.voltage_V + 1e-3) - step(x0, op.voltage_V - 1e-3)) / 2e-3;
  const Eigen::Matrix3d a = phi.log() / kDt_s;

  // B from Gamma = integral of e^(A t) B over the step: B = (A dt) (Phi - I)^-1 Gamma / dt.
  const Eigen::Vector3d b = a * (phi - Eigen::Matrix3d::Identity()).inverse() * gamma;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double scale = std::max(std::abs(m.a(i, j)), 1.0);
      EXPECT_NEAR(a(i, j), m.a(i, j), 2e-3 * scale) << "A(" << i << "," << j << ")";
    }
    EXPECT_NEAR(b[i], m.b[i], 2e-3 * std::max(std::abs(m.b[i]), 1.0)) << "B(" << i << ")";
  }
}

// With the coil off the ball falls freely (b = 0.1 N s/m barely matters: 0.5 1/s) onto the floor:
// a real contact, reported once, at about sqrt(2 d / g); the ball then rests on the floor.
TEST(MaglevBallTest, FallsToTheFloorAndReportsIt) {
  MaglevParams params;
  params.restitution = 0.0;
  MaglevBall ball(params);
  ball.SetState(ball.operating_point().gap_m, 0.0, 0.0);
  ball.SetVoltage(0.0);
  long step = 0;
  Advance(ball, 0.5, step);
  ASSERT_EQ(ball.events().size(), 1u);
  EXPECT_EQ(ball.events()[0].what, "ball hit the floor");
  const double drop =
      params.floor_gap_m - 2.0 * params.ball_radius_m - ball.operating_point().gap_m;
  EXPECT_NEAR(ball.events()[0].time_s, std::sqrt(2.0 * drop / 9.81), 5e-3);
  EXPECT_NEAR(ball.gap_m(), params.floor_gap_m - 2.0 * params.ball_radius_m, 1e-4);
  EXPECT_NEAR(ball.speed_m_s(), 0.0, 1e-3);
}

// Full voltage pulls the ball up against the magnet face: contact, not a singularity.
TEST(MaglevBallTest, TouchesTheMagnetAndStaysFinite) {
  MaglevBall ball({});
  ball.SetVoltage(12.0);
  long step = 0;
  Advance(ball, 0.5, step);
  ASSERT_FALSE(ball.events().empty());
  EXPECT_EQ(ball.events()[0].what, "ball touched the magnet");
  EXPECT_NEAR(ball.gap_m(), 0.0, 1e-4);
  EXPECT_TRUE(std::isfinite(ball.speed_m_s()));
}

TEST(MaglevBallTest, RejectsImpossibleParameters) {
  MaglevParams negative_mass;
  negative_mass.mass_kg = -0.2;
  EXPECT_THROW(MaglevBall{negative_mass}, std::invalid_argument);
  MaglevParams inside;
  inside.initial_gap_m = -0.01;
  EXPECT_THROW(MaglevBall{inside}, std::invalid_argument);
}

}  // namespace
}  // namespace gearsim::models
