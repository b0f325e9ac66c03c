// The teeth law (involute hulls colliding in Bullet) against the lumped dead-zone law on the same
// play and inertias: the closed loop's step and its kicked hunting cycle.
//
// What should differ, and so the tolerances, stated before looking:
// - the play: the hulls are polygons inside the involute teeth, so the teeth law's play exceeds
//   the computed one by at most 2 (e_1 + e_2) / r_b (FlankChordError, 0.33 % of 0.974 deg for the
//   16 default chords); the lumped law gets the computed play;
// - contact stiffness: none in either (both rigid, velocity-level rows landing the flanks); the
//   teeth law's penetrations are those its ERP leaves (observed <= 0.2 um, 2e-5 rad);
// - more than one tooth pair: with involutes, every pair in contact pushes along the same line of
//   action with the same lever r_b, so how the load is shared does not move the wheels;
// - the rolling contact point: the ratio of involute gears is exactly z_1 / z_2 wherever the
//   contact is; only the polygon makes it ripple (the transmission error).
// Hence: quantities proportional to the play (a cycle's peak-to-peak) within 3 x the play error,
// 1 %; the cycle's period within 1 %; settling within one control period and overshoot within
// 0.05 percentage points (times are sampled at the control period).

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "sim/core/units.h"
#include "sim/run/limit_cycle.h"
#include "sim/run/run_outputs.h"
#include "sim/run/run_scenario.h"
#include "tests/support/scenes.h"

namespace gearsim::sim {
namespace {

using testing::LoadScene;

// servo_pid_teeth.yaml, and servo_pid_backlash.yaml given that scene's computed play.
struct Pair {
  ScenarioConfig teeth, lumped;
};

Pair Scenes(const std::vector<std::string>& overrides) {
  Pair p;
  p.teeth = LoadScene("servo_pid_teeth.yaml", overrides);
  const double play = p.teeth.servo().train.motor_load.backlash_rad;
  std::vector<std::string> lumped = overrides;
  lumped.push_back(fmt::format("plant.meshes.motor_load.backlash_deg={:.17g}", RadToDeg(play)));
  p.lumped = LoadScene("servo_pid_backlash.yaml", lumped);
  return p;
}

TEST(TeethCrossValidationTest, PidStepAgreesWithTheDeadZone) {
  // r = 10 deg with d = +0.5 V: a step that overshoots (7.7 % with this play).
  // With 1 deg of play the load cannot settle within the scene's +-1 % of 10 deg (a tenth of the
  // play): judged, like the lab's state-feedback loops, in +-5 %.
  const Pair p = Scenes({"reference.amplitude_deg=10", "metrics.settling_band_pct=5"});
  const RunResult teeth = RunScenario(p.teeth);
  const RunResult lumped = RunScenario(p.lumped);
  ASSERT_TRUE(teeth.metrics.settling_time_s && lumped.metrics.settling_time_s);
  EXPECT_NEAR(*teeth.metrics.settling_time_s, *lumped.metrics.settling_time_s, 1e-3 + 1e-9);
  EXPECT_GT(lumped.metrics.overshoot_pct, 1.0);  // a step that overshoots: the test can fail
  EXPECT_NEAR(teeth.metrics.overshoot_pct, lumped.metrics.overshoot_pct, 0.05);
}

TEST(TeethCrossValidationTest, KickedHuntingCycleAgreesWithTheDeadZone) {
  const Pair p = Scenes({"plant.load_kick.time_s=3", "plant.load_kick.speed_deg_s=15"});
  LimitCycle cycle[2];
  int i = 0;
  for (const ScenarioConfig* config : {&p.teeth, &p.lumped}) {
    const RunResult r = RunScenario(*config);
    cycle[i++] = DetectLimitCycle(r.recorder.times(), r.recorder.Column("load_gear.angle_rad"), 3.5,
                                  DegToRad(0.01));
  }
  ASSERT_TRUE(cycle[0].found) << cycle[0].verdict;
  ASSERT_TRUE(cycle[1].found) << cycle[1].verdict;
  EXPECT_NEAR(cycle[0].peak_to_peak / cycle[1].peak_to_peak, 1.0, 0.01);
  EXPECT_NEAR(cycle[0].period_s / cycle[1].period_s, 1.0, 0.01);
  EXPECT_GT(cycle[1].cycles, 20);
}

// The same scene and seed give the same bytes, tooth contacts and all.
TEST(TeethCrossValidationTest, TeethRunsAreByteIdentical) {
  const ScenarioConfig config = LoadScene("servo_pid_teeth.yaml", {"simulation.duration_s=1.5"});
  std::string csv[2];
  for (std::string& text : csv) {
    std::ostringstream out;
    RunScenario(config).recorder.WriteCsv(out);
    text = out.str();
  }
  EXPECT_EQ(csv[0], csv[1]);
  EXPECT_NE(csv[0].find("motor_load.transmission_error_rad"), std::string::npos);
  EXPECT_NE(csv[0].find("motor_load.tooth_pairs"), std::string::npos);
  EXPECT_NE(csv[0].find("motor_load.normal_force_N"), std::string::npos);
}

}  // namespace
}  // namespace gearsim::sim

namespace gearsim::sim {
namespace {

// The recorded tooth_pairs of the lab step: its one-pair stretches, by the load gear's angle,
// are 2 - epsilon of a mesh period on either flank (the quasi-static share of two pairs is
// epsilon - 1 of the roll angle), whatever the speed. A window's time average is not that share:
// the load crawls into its set point (a third of a mesh period in the last 0.2 s here) and sits
// where it stops, in a two-pair stretch, and while it flies across the play no pair touches. The
// record is taken every physics step (control period = physics step) so that the stretches are
// resolved to a step's roll (0.012 of a mesh period at the step's top speed).
TEST(TeethCrossValidationTest, OnePairStretchesOfTheStepAreTwoMinusTheContactRatio) {
  const ScenarioConfig c = LoadScene(
      "servo_pid_teeth.yaml",
      {"simulation.control_period_s=0.0001", "reference.time_s=0.05", "simulation.duration_s=0.6"});
  const RunResult r = RunScenario(c);
  const std::vector<double> pairs = r.recorder.Column("motor_load.tooth_pairs");
  const std::vector<double> angle = r.recorder.Column("load_gear.angle_rad");
  const std::vector<double> times = r.recorder.times();
  const double pitch = 2.0 * kPi / c.servo().train.load_gear.teeth;
  const double eps =
      models::MeshGeometryOf(c.servo().train, models::Mesh::kMotorLoad).contact_ratio;
  std::vector<double> stretches;  // one-pair stretches between two two-pair ones, in pitches
  std::size_t start = 0;
  for (std::size_t i = 1; i < pairs.size(); ++i) {
    if (pairs[i] == 1 && pairs[i - 1] == 2) start = i;
    if (pairs[i] == 2 && pairs[i - 1] == 1 && start > 0) {
      stretches.push_back(std::abs(angle[i] - angle[start]) / pitch);
      start = 0;
    }
    if (pairs[i] == 0) start = 0;  // in flight across the play
  }
  ASSERT_GE(stretches.size(), 4u);
  for (double s : stretches) EXPECT_NEAR(s, 2.0 - eps, 0.02);
  // The time average over the step's last 0.2 s: the crawl, all of it two pairs.
  double sum = 0.0;
  int count = 0;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (times[i] >= 0.4) {
      sum += pairs[i];
      ++count;
    }
  }
  EXPECT_EQ(sum / count, 2.0);
}

}  // namespace
}  // namespace gearsim::sim
