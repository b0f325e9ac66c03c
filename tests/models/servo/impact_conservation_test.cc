// Conservation across dead-zone impacts, with no motor and no friction: the train is two free
// inertias (motor side J1 = J_m N^2 + J_mg, load side J2 = J_lg + J_sg) joined by the play.
//
//   momentum  p = J1 w1 + J2 w2                    conserved by every impact
//   energy    E = (J1 w1^2 + J2 w2^2) / 2 = p^2 / (2 (J1 + J2)) + mu v^2 / 2,
//             mu = J1 J2 / (J1 + J2),  v = w2 - w1 (relative speed)
// An impact with restitution e maps v to -e v, so it removes (1 - e^2) mu v^2 / 2: e = 1 keeps E,
// e = 0 leaves only the centre-of-mass part.

#include <gtest/gtest.h>

#include <cmath>

#include "models/servo/gear_train.h"
#include "sim/core/units.h"

namespace gearsim::models {
namespace {

struct Totals {
  double momentum, energy;
  int impacts;
};

Totals Simulate(double restitution, int steps) {
  GearTrainParams params;
  params.motor_load.backlash_rad = DegToRad(2.0);
  params.motor_load.restitution = restitution;
  GearTrain train(params);
  // Motor side spinning at 10 rad/s, load at rest in the middle of the play.
  const auto ratio = RatiosToLoad(params);
  train.SetState(Body::kRotor, 0.0, 10.0 * ratio[0]);
  train.SetState(Body::kMotorGear, 0.0, 10.0);
  for (int k = 0; k < steps; ++k) {
    train.SetMotorTorque(0.0);
    train.PreStep();
    train.StepPhysics(1e-4);
  }
  const int impacts = train.impacts(Mesh::kMotorLoad);
  const auto j = ResolveInertias(params);
  const double j1 = j[0] * ratio[0] * ratio[0] + j[1];
  const double j2 = j[2] + j[3];
  const double w1 = train.speed_rad_s(Body::kMotorGear);
  const double w2 = train.speed_rad_s(Body::kLoadGear);
  return {j1 * w1 + j2 * w2, 0.5 * (j1 * w1 * w1 + j2 * w2 * w2), impacts};
}

TEST(ImpactConservationTest, ElasticImpactsKeepMomentumAndEnergy) {
  GearTrainParams params;
  const auto j = ResolveInertias(params);
  const double j1 = j[0] * 196.0 + j[1];
  const Totals before{j1 * 10.0, 0.5 * j1 * 100.0, 0};
  const Totals after = Simulate(1.0, 20000);  // 2 s: the teeth rattle across the play
  EXPECT_GE(after.impacts, 10);
  // Rounding over 20000 steps (and the rows' correction of it) moves p by ~1e-12 relative.
  EXPECT_NEAR(after.momentum, before.momentum, 1e-10 * before.momentum);
  EXPECT_NEAR(after.energy, before.energy, 1e-9 * before.energy);
}

TEST(ImpactConservationTest, PlasticImpactLeavesTheCentreOfMassEnergy) {
  GearTrainParams params;
  const auto j = ResolveInertias(params);
  const double j1 = j[0] * 196.0 + j[1], j2 = j[2] + j[3];
  const Totals after = Simulate(0.0, 5000);
  EXPECT_EQ(after.impacts, 1);  // one impact, then they move together
  const double p = j1 * 10.0;
  EXPECT_NEAR(after.momentum, p, 1e-10 * p);
  EXPECT_NEAR(after.energy, p * p / (2.0 * (j1 + j2)), 1e-9 * after.energy);
}

// e = 0.5: each impact halves the relative speed, so the k-th impact comes b / (v0 e^(k-1)) after
// the one before (the first after b/2 / v0), and after n impacts E = E_cm + e^(2n) mu v0^2 / 2.
TEST(ImpactConservationTest, PartialRestitutionRemovesItsShareOfTheRelativeEnergy) {
  GearTrainParams params;
  const auto j = ResolveInertias(params);
  const double j1 = j[0] * 196.0 + j[1], j2 = j[2] + j[3];
  const double mu = j1 * j2 / (j1 + j2);
  const double p = j1 * 10.0, e = 0.5, v0 = 10.0, b = DegToRad(2.0);
  const double end_s = 0.1;
  int expected_impacts = 0;
  for (double t = 0.5 * b / v0, v = v0; t < end_s; v *= e, t += b / v) ++expected_impacts;
  const Totals after = Simulate(e, static_cast<int>(end_s / 1e-4));
  ASSERT_EQ(after.impacts, expected_impacts);
  const double expected =
      p * p / (2.0 * (j1 + j2)) + std::pow(e, 2 * after.impacts) * 0.5 * mu * v0 * v0;
  EXPECT_NEAR(after.energy, expected, 1e-9 * expected);
}

}  // namespace
}  // namespace gearsim::models
