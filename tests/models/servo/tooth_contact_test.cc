// The teeth law in Bullet against the involute geometry it is built from.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "models/servo/play_probe.h"
#include "models/servo/servo_plant.h"
#include "sim/core/gear_errors.h"
#include "sim/core/units.h"

namespace gearsim::models {
namespace {

constexpr double kDt_s = 1e-4;

GearTrainParams TeethTrain() {
  GearTrainParams p;
  p.motor_load.law = ContactLaw::kTeeth;
  return p;
}

// What the exact involutes leave between the probe's stops and the formula: GJK's distance,
// accurate to about 1e-6 of a distance of micrometres, and the landing of the speculative contact
// (observed at most 6.3e-10 rad over the cases below).
constexpr double kPlayTolerance_rad = 2e-9;

// The play probe (hold the driven wheel, turn the driver slowly both ways) finds the play that
// MeshOf computes from the tolerances; the stops lie symmetrically about the centred phase of
// TrainLayout.
TEST(ToothContactTest, MeasuredPlayIsTheComputedPlay) {
  struct Case {
    const char* what;
    GearTrainParams train;
    Mesh mesh;
  };
  std::vector<Case> cases;
  {
    GearTrainParams p = TeethTrain();
    p.motor_gear.thinning_m = 0.17e-3;
    cases.push_back({"thinned motor gear", p, Mesh::kMotorLoad});
  }
  {
    GearTrainParams p = TeethTrain();
    p.motor_load.centre_distance_error_m = 0.03e-3;
    cases.push_back({"centre distance error", p, Mesh::kMotorLoad});
  }
  {
    GearTrainParams p = TeethTrain();
    p.load_sensor.law = ContactLaw::kTeeth;
    p.motor_gear.teeth = 30;
    p.sensor_gear.teeth = 52;
    p.motor_gear.profile_shift = 0.3;
    p.load_gear.thinning_m = 0.02e-3;
    p.sensor_gear.thinning_m = 0.05e-3;
    p.load_sensor.centre_distance_error_m = 0.01e-3;
    cases.push_back({"shifted 30:40, motor-load", p, Mesh::kMotorLoad});
    cases.push_back({"shifted 40:52, load-sensor", p, Mesh::kLoadSensor});
  }
  for (Case& c : cases) {
    const double computed = MeshGeometryOf(c.train, c.mesh).play_at_driven_rad;
    (c.mesh == Mesh::kMotorLoad ? c.train.motor_load : c.train.load_sensor).backlash_rad = computed;
    c.train.Validate(kDt_s);
    const PlayMeasurement m = MeasurePlay(c.train, c.mesh, kDt_s);
    EXPECT_GT(computed, DegToRad(0.1)) << c.what;
    EXPECT_NEAR(m.play_rad(), computed, kPlayTolerance_rad) << c.what;
    EXPECT_NEAR(m.upper_rad, -m.lower_rad, kPlayTolerance_rad) << c.what;
  }
}

// Runout on both wheels: at each place on the load gear's revolution the probe finds the play
// the involute relation gives at the centre distance the eccentric rings leave there
// (PlayAlongRevolutionOf; the probe takes the driven wheel's body angle, physical = sense x body).
TEST(ToothContactTest, MeasuredPlayAlongTheRevolutionIsTheComputedOne) {
  GearTrainParams p = TeethTrain();
  p.motor_gear.thinning_m = 0.17e-3;
  p.motor_gear.runout_m = 20e-6;
  p.motor_gear.runout_phase_rad = 0.7;
  p.load_gear.runout_m = 30e-6;
  p.load_gear.runout_phase_rad = -2.0;
  p.motor_load.backlash_rad = MeshGeometryOf(p, Mesh::kMotorLoad).play_at_driven_rad;
  const auto along = PlayAlongRevolutionOf(p, Mesh::kMotorLoad);
  ASSERT_EQ(along.size(), static_cast<std::size_t>(kPlaySamplesPerRevolution));
  const double sense = PhysicalSense()[static_cast<int>(Body::kLoadGear)];
  double low = 1.0, high = 0.0;
  for (int i = 0; i < kPlaySamplesPerRevolution; i += kPlaySamplesPerRevolution / 6) {
    const PlayAtAngle& at = along[i];
    const PlayMeasurement m = MeasurePlay(p, Mesh::kMotorLoad, kDt_s, sense * at.driven_angle_rad);
    EXPECT_NEAR(m.play_rad(), at.play_rad, kPlayTolerance_rad) << "at " << at.driven_angle_rad;
    low = std::min(low, m.play_rad());
    high = std::max(high, m.play_rad());
  }
  EXPECT_GT(high - low, DegToRad(0.03));  // the runout shows: the play moves along the revolution
}

// Pitch deviations on both wheels (15 um, seeded patterns) with the motor gear's runout: the
// probe finds the play of the pair that touches first on each side, as PlayAlongRevolutionOf
// computes it from the teeth's positions, at 52 places over the revolution. Where the stop is a
// pair on the path of contact the two agree as for perfect wheels; where a tip corner touches
// first (a pair off the path, its teeth moved towards each other), Bullet's stop lands within
// kCornerTolerance_rad of the geometry's: less than one step of the probe (it closes 1/500 of
// the half play, 1.7e-5 rad, a step; 1.2e-5 rad at most here, 7.7e-6 with a collision margin 100
// times smaller). Without the corners the computed play was up to 2e-3 rad too large at 14 of the
// places.
TEST(ToothContactTest, MeasuredPlayWithPitchDeviationsIsTheComputedOne) {
  constexpr double kCornerTolerance_rad = 1.5e-5;
  GearTrainParams p = TeethTrain();
  p.motor_gear.thinning_m = 0.17e-3;
  p.motor_gear.runout_m = 20e-6;
  p.motor_gear.runout_phase_rad = 0.7;
  for (GearSpec* gear : {&p.motor_gear, &p.load_gear}) gear->pitch_deviation_m = 15e-6;
  p.motor_gear.tooth_position_m = PitchPattern(p.motor_gear.teeth, 15e-6, 47);
  p.load_gear.tooth_position_m = PitchPattern(p.load_gear.teeth, 15e-6, 11);
  p.motor_load.backlash_rad = MeshGeometryOf(p, Mesh::kMotorLoad).play_at_driven_rad;
  const auto along = PlayAlongRevolutionOf(p, Mesh::kMotorLoad);
  const double sense = PhysicalSense()[static_cast<int>(Body::kLoadGear)];
  int exact = 0, places = 0;
  double low = 1.0, high = 0.0;
  for (int i = 0; i < kPlaySamplesPerRevolution; i += 7) {
    const PlayAtAngle& at = along[i];
    const PlayMeasurement m = MeasurePlay(p, Mesh::kMotorLoad, kDt_s, sense * at.driven_angle_rad);
    EXPECT_NEAR(m.play_rad(), at.play_rad, kCornerTolerance_rad) << "at " << at.driven_angle_rad;
    exact += std::abs(m.play_rad() - at.play_rad) <= kPlayTolerance_rad;
    ++places;
    low = std::min(low, m.play_rad());
    high = std::max(high, m.play_rad());
  }
  EXPECT_GE(exact, places / 2);
  // The pitch deviations show: from tooth to tooth the play moves by far more than runout's.
  EXPECT_GT(high - low, DegToRad(0.15));
}

// A pair is solved once it is within what `speculation_reach` steps can close: from 1 (what the
// step itself can close) up, the flanks land where they are, so the play measured is the same.
TEST(ToothContactTest, MeasuredPlayDoesNotDependOnTheSpeculationReach) {
  for (const double reach : {1.0, 16.0}) {
    GearTrainParams p = TeethTrain();
    p.motor_gear.thinning_m = 0.17e-3;
    p.tooth_contact.speculation_reach = reach;
    const double computed = MeshGeometryOf(p, Mesh::kMotorLoad).play_at_driven_rad;
    p.motor_load.backlash_rad = computed;
    const PlayMeasurement m = MeasurePlay(p, Mesh::kMotorLoad, kDt_s);
    EXPECT_NEAR(m.play_rad(), computed, kPlayTolerance_rad) << "reach " << reach;
  }
}

// The probe itself, on the dead-zone rows whose flanks are exact: it finds the backlash.
TEST(ToothContactTest, ProbeFindsTheDeadZoneBacklash) {
  GearTrainParams p;
  p.motor_load.backlash_rad = DegToRad(0.7);
  const PlayMeasurement m = MeasurePlay(p, Mesh::kMotorLoad, kDt_s);
  // The rows land the flank to within 1e-10 of it (MeshConstraint's touching tolerance aside).
  EXPECT_NEAR(m.play_rad(), DegToRad(0.7), 1e-9);
  EXPECT_NEAR(m.upper_rad, DegToRad(0.35), 1e-9);
}

// Zero tolerances: the teeth touch on both flanks and hold the ideal ratio, within the contact's
// penetration (what the rigid contact's ERP leaves: its only compliance). Driven back and forth
// at full voltage with a braked load so that the mesh carries torque both ways.
TEST(ToothContactTest, ZeroTolerancesKeepTheIdealRatio) {
  ServoParams params;
  params.train = TeethTrain();
  params.train.load_friction_Nm_s_per_rad = 2e-3;
  ServoPlant plant(params);
  double worst = 0.0, deepest = 0.0;
  for (long k = 0; k < 4000; ++k) {
    const double volts = k < 2000 ? 5.0 : -5.0;
    HoldCommand(plant, {&volts, 1}, k, 1, kDt_s);
    worst = std::max(worst, std::abs(plant.train().gap_rad(Mesh::kMotorLoad)));
    deepest = std::max(deepest, plant.train().penetration_m(Mesh::kMotorLoad));
  }
  EXPECT_LT(deepest, 1e-6);
  EXPECT_LT(worst, deepest / params.train.load_gear.base_radius_m() + kPlayTolerance_rad);
  EXPECT_GT(std::abs(plant.train().speed_rad_s(Body::kLoadGear)), 5.0);  // it turned
}

// Under load at steady speed, two pairs touch for the share (epsilon - 1) of a mesh period, the
// involute contact ratio: 1.714 for two standard 40-tooth wheels at 20 deg. The count reads
// high by the stretch in which the next pair's tip corner is within the contact band before it
// engages (observed +0.016), never low.
TEST(ToothContactTest, TwoPairsTouchForTheContactRatioShareOfTheTime) {
  ServoParams params;
  params.train = TeethTrain();
  params.train.motor_gear.thinning_m = 0.05e-3;
  params.train.load_friction_Nm_s_per_rad = 2e-3;
  params.train.motor_load.backlash_rad =
      MeshGeometryOf(params.train, Mesh::kMotorLoad).play_at_driven_rad;
  ServoPlant plant(params);
  const double epsilon = MeshGeometryOf(params.train, Mesh::kMotorLoad).contact_ratio;
  long loaded = 0, two = 0;
  for (long k = 0; k < 6000; ++k) {
    const double volts = 5.0;
    HoldCommand(plant, {&volts, 1}, k, 1, kDt_s);
    if (k < 2000) continue;  // through the start and the first impact
    const int pairs = plant.train().tooth_pairs_in_contact(Mesh::kMotorLoad);
    loaded += pairs > 0;
    two += pairs == 2;
  }
  ASSERT_GT(loaded, 3900);
  // The load turns 20 mesh periods in the window: the share is sampled finely enough.
  const double share = static_cast<double>(two) / loaded;
  EXPECT_GE(share, epsilon - 1.0 - 0.005);
  EXPECT_LE(share, epsilon - 1.0 + 0.03);
}

}  // namespace
}  // namespace gearsim::models
