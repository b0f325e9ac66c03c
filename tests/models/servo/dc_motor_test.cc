#include "models/servo/dc_motor.h"

#include <gtest/gtest.h>

#include <cmath>

namespace gearsim::models {
namespace {

// Locked rotor (w = 0), voltage step V at t = 0, i(0) = 0:
//   L di/dt + R i = V   =>   i(t) = V/R (1 - e^(-R t / L)).
// The exponential update is exact for held v and w, so the only residual is rounding.
TEST(DcMotorTest, LockedRotorCurrentIsTheExactExponential) {
  const DcMotorParams params{2.6, 0.18e-3, 7.67e-3};
  DcMotor motor(params);
  const double volts = 5.0;
  const double dt_s = 1e-4;                // 1.44 electrical time constants per step
  constexpr double kCurrentTol_A = 1e-14;  // observed 2.2e-16
  for (int k = 1; k <= 50; ++k) {
    motor.Step(volts, 0.0, dt_s);
    const double t = k * dt_s;
    const double expected = volts / params.resistance_ohm *
                            -std::expm1(-params.resistance_ohm * t / params.inductance_H);
    EXPECT_NEAR(motor.current_A(), expected, kCurrentTol_A) << "step " << k;
  }
}

// The torque handed to the mechanics is k_phi times the exact mean current over the step:
//   mean i = i_ss + (i0 - i_ss) (1 - e^-x) / x,  x = R dt / L.
TEST(DcMotorTest, TorqueIsTheMeanCurrentOverTheStep) {
  const DcMotorParams params{2.6, 0.18e-3, 7.67e-3};
  DcMotor motor(params);
  const double dt_s = 1e-4;
  const double torque = motor.Step(5.0, 0.0, dt_s);
  const double x = params.resistance_ohm * dt_s / params.inductance_H;
  const double steady = 5.0 / params.resistance_ohm;
  const double mean = steady - steady * (1.0 - std::exp(-x)) / x;
  EXPECT_NEAR(torque, params.torque_constant_Nm_per_A * mean, 1e-15);
}

// L = 0 is the design model exactly: i = (v - k w) / R at once.
TEST(DcMotorTest, ZeroInductanceIsQuasiStatic) {
  DcMotor motor({2.6, 0.0, 7.67e-3});
  const double torque = motor.Step(3.0, 100.0, 1e-4);
  const double current = (3.0 - 7.67e-3 * 100.0) / 2.6;
  EXPECT_DOUBLE_EQ(motor.current_A(), current);
  EXPECT_DOUBLE_EQ(torque, 7.67e-3 * current);
}

TEST(DcMotorTest, RejectsImpossibleParameters) {
  EXPECT_THROW(DcMotor({0.0, 0.0, 7.67e-3}), std::invalid_argument);
  EXPECT_THROW(DcMotor({2.6, -1e-3, 7.67e-3}), std::invalid_argument);
  EXPECT_THROW(DcMotor({2.6, 0.0, 0.0}), std::invalid_argument);
}

}  // namespace
}  // namespace gearsim::models
