#include "models/servo/servo_linear_model.h"

#include <gtest/gtest.h>

#include <cmath>

namespace gearsim::models {
namespace {

// docs/model.md numbers worked out by hand (N = 14, k = 7.67e-3, R = 2.6, J_m = 3.87e-7, J_l
// = 3.42e-5):
//   J_eq = 3.87e-7 * 196 + 3.42e-5           = 1.10052e-4 kg m^2
//   N k  = 0.10738;  (N k)^2 = 0.0115304644
//   a    = -(N k)^2 / (R J_eq) = -0.0115304644 / 2.861352e-4 = -40.297259...  1/s
//   b    =  N k / (R J_eq)     =  0.10738 / 2.861352e-4      = 375.277141... rad/(V s^2)
//   theta/V = 0.10738 / (2.861352e-4 s^2 + 0.0115304644 s) = 9.312721 / (s (0.02481558 s + 1))
//   K_T = (180/pi) 5/176 = 1.62772 V/rad
TEST(ServoLinearModelTest, MatchesTheSpecNumbers) {
  ServoParams params;  // the defaults are the parameters of docs/model.md
  params.sensor.gain_V_per_rad = 1.6277;
  const ServoLinearModel m = LinearizeServo(params);
  constexpr double kRel = 1e-12;
  EXPECT_DOUBLE_EQ(m.total_ratio, 14.0);
  EXPECT_NEAR(m.j_eq_kg_m2, 1.10052e-4, 1.10052e-4 * kRel);
  EXPECT_NEAR(m.a_per_s, -40.2972594773, 1e-9);
  EXPECT_NEAR(m.b_rad_per_V_s2, 375.277141715, 1e-8);
  EXPECT_NEAR(m.numerator, 0.10738, 1e-15);
  EXPECT_NEAR(m.denominator[0], 2.861352e-4, 1e-16);
  EXPECT_NEAR(m.denominator[1], 0.0115304644, 1e-15);
  EXPECT_EQ(m.denominator[2], 0.0);
  EXPECT_NEAR(m.gain_rad_per_V_s, 9.312721177, 1e-8);
  EXPECT_NEAR(m.time_constant_s, 0.02481558332, 1e-10);
}

// The wheels carry their share of J_l by default: whatever the gears weigh, the reflected sum
// at the load axis is J_m N^2 + J_l. With tooth counts 20:40 the motor gear turns twice as fast
// as the load, so N doubles and the motor gear counts four times.
TEST(ServoLinearModelTest, ReflectedInertiaFollowsToothCounts) {
  ServoParams params;
  params.train.motor_gear.teeth = 20;
  params.train.load_gear.teeth = 40;
  const ServoLinearModel m = LinearizeServo(params);
  EXPECT_DOUBLE_EQ(m.total_ratio, 28.0);
  EXPECT_NEAR(m.j_eq_kg_m2, 3.87e-7 * 28.0 * 28.0 + 3.42e-5, 1e-18);
  const auto j = ResolveInertias(params.train);
  const double motor_gear = 0.5 * 0.01 * std::pow(0.5 * 0.5e-3 * 20, 2);
  EXPECT_NEAR(j[1], motor_gear, 1e-20);
  EXPECT_NEAR(j[2] + 4.0 * j[1] + j[3], 3.42e-5, 1e-18);
}

TEST(ServoLinearModelTest, PerWheelInertiasAddUp) {
  ServoParams params;
  params.train.inertia_mode = InertiaMode::kPerWheel;
  params.train.load_gear.inertia_kg_m2 = 2e-5;
  const double j_wheel = 0.5 * 0.01 * 0.01 * 0.01;  // 40 teeth, m = 0.5 mm: r = 10 mm
  const ServoLinearModel m = LinearizeServo(params);
  EXPECT_NEAR(m.j_eq_kg_m2, 3.87e-7 * 196.0 + j_wheel + 2e-5 + j_wheel, 1e-18);
}

}  // namespace
}  // namespace gearsim::models
