#include "models/servo/gear_train.h"

#include <gtest/gtest.h>

#include <cmath>

#include "models/servo/servo_linear_model.h"
#include "models/servo/servo_plant.h"

namespace gearsim::models {
namespace {

constexpr double kDt_s = 1e-4;

// Advances the plant by physics step k with the amplifier held at `volts`.
void Step(ServoPlant& plant, double volts, long k) { HoldCommand(plant, {&volts, 1}, k, 1, kDt_s); }

// Open loop, zero play, L = 0, amplifier at V from rest. The reduced model
//     J_eq w' = -(N k)^2/R w + (N k / R) V      (a = -40.30 1/s, b = 375.3 rad/(V s^2))
// gives  w(t) = w_ss (1 - e^(a t)),  theta(t) = w_ss (t - (1 - e^(a t)) / (-a)),  w_ss = -b V / a.
//
//   V --> [ armature ] --tau--> rotor ==N=14==> motor gear ==1:1==> load gear ==1:1==> sensor
//
// Bullet integrates with symplectic Euler and the back-EMF torque is explicit over each step:
// for w' = a w + b V that is explicit Euler, whose speed error is (dt/2) a^2 t e^(a t) w_ss to
// first order, largest at t = 1/|a|: (dt/2) |a| w_ss / e = 0.0345 rad/s (observed 0.0346). The
// angle integrates it: observed 4.7e-3 rad on 230 rad.
TEST(GearTrainTest, OpenLoopStepMatchesTheLinearModel) {
  ServoParams params;
  ServoPlant plant(params);
  const ServoLinearModel model = LinearizeServo(params);
  const double volts = 5.0;
  const double a = model.a_per_s;
  const double w_ss = -model.b_rad_per_V_s2 * volts / a;
  const double predicted_speed_error = 0.5 * kDt_s * std::abs(a) * w_ss / std::exp(1.0);
  const double speed_tol_rad_s = 1.2 * predicted_speed_error;
  constexpr double kAngleTol_rad = 1e-2;
  double worst_speed = 0.0, worst_angle = 0.0;
  for (int k = 0; k < 50000; ++k) {
    Step(plant, volts, k);
    const double t = (k + 1) * kDt_s;
    const double w = w_ss * -std::expm1(a * t);
    const double theta = w_ss * (t + std::expm1(a * t) / (-a));
    worst_speed = std::max(worst_speed, std::abs(plant.train().speed_rad_s(Body::kLoadGear) - w));
    worst_angle = std::max(worst_angle, std::abs(plant.train().angle_rad(Body::kLoadGear) - theta));
  }
  EXPECT_LT(worst_speed, speed_tol_rad_s);
  EXPECT_GT(worst_speed, 0.8 * predicted_speed_error);  // the error is the integrator's, as derived
  EXPECT_LT(worst_angle, kAngleTol_rad);
  EXPECT_NEAR(plant.train().speed_rad_s(Body::kLoadGear), w_ss, 1e-9 * w_ss);
}

// Zero play: every body angle stays at its kinematic ratio to the load angle, with reversals
// at full voltage (the rotor turns back and forth by ~1300 rad). The rows are exact, so the only
// error is rounding of q += dt qd: observed 8e-16 relative, far inside 1e-9.
TEST(GearTrainTest, ZeroPlayKeepsEveryRatioExact) {
  ServoParams params;
  params.train.motor_gear.teeth = 30;  // non-trivial ratios: 40/30 and 40/52
  params.train.sensor_gear.teeth = 52;
  ServoPlant plant(params);
  const auto ratio = RatiosToLoad(params.train);
  double worst = 0.0;
  for (int k = 0; k < 100000; ++k) {
    const double volts = (k / 7000) % 2 == 0 ? 5.0 : -5.0;
    Step(plant, volts, k);
    const double load = plant.train().angle_rad(Body::kLoadGear);
    for (Body body : {Body::kRotor, Body::kMotorGear, Body::kSensorGear}) {
      const double expected = ratio[static_cast<int>(body)] * load;
      const double scale = std::max(std::abs(expected), 1.0);
      worst = std::max(worst, std::abs(plant.train().angle_rad(body) - expected) / scale);
    }
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(std::abs(plant.train().angle_rad(Body::kRotor)), 100.0);  // it really turned
}

// Rigid train, constant motor torque tau, no friction: the load accelerates at
//   alpha = tau N / J_eq  with  J_eq = sum J_i r_i^2  (r_i = body ratio to the load)
// and the gearhead passes tau_out = N tau - J_m N^2 alpha... to the motor gear. Checked every step.
TEST(GearTrainTest, ConstantTorqueAcceleratesTheReflectedInertia) {
  GearTrainParams params;
  params.motor_gear.teeth = 25;
  GearTrain train(params);
  const auto ratio = RatiosToLoad(params);
  const double j_eq = ReflectedInertiaAtLoad(params);
  const double torque_Nm = 2e-3;
  const double alpha = torque_Nm * ratio[0] / j_eq;
  const auto inertia = ResolveInertias(params);
  // Rounding of angles of ~5000 rad (rotor) leaves ~1e-12 rad in the gaps, which the rows
  // correct at erp/dt: ~1e-8 relative noise on the acceleration (observed 1.1e-8).
  constexpr double kAccelerationRelTol = 1e-7;
  // The rows' position correction (erp on a 1e-14 rad gap) leaves ~1e-11 N m (observed 7e-12).
  constexpr double kTorqueTol_Nm = 1e-10;
  double previous_speed = 0.0;
  for (int k = 1; k <= 20000; ++k) {
    train.SetMotorTorque(torque_Nm);
    train.PreStep();
    train.StepPhysics(kDt_s);
    const double speed = train.speed_rad_s(Body::kLoadGear);
    ASSERT_NEAR((speed - previous_speed) / kDt_s, alpha, kAccelerationRelTol * alpha) << k;
    previous_speed = speed;
    // The motor-load mesh drives the load and the sensor gear behind it.
    const double sensor = inertia[3] * ratio[3] * ratio[3];
    ASSERT_NEAR(train.mesh_torque_Nm(Mesh::kMotorLoad), (inertia[2] + sensor) * alpha,
                kTorqueTol_Nm);
  }
  // Semi-implicit Euler: theta_k = alpha dt^2 k (k + 1) / 2, exactly.
  const double steps = 20000.0;
  EXPECT_NEAR(train.angle_rad(Body::kLoadGear), alpha * kDt_s * kDt_s * steps * (steps + 1) / 2,
              1e-9);
}

TEST(GearTrainTest, RejectsWheelsHeavierThanTheLoad) {
  GearTrainParams params;
  params.motor_gear.mass_kg = 1.0;  // 5e-5 kg m^2 > J_l
  EXPECT_THROW(params.Validate(1e-4), std::invalid_argument);
}

}  // namespace
}  // namespace gearsim::models
