#include "sim/analysis/backlash_prediction.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim/run/limit_cycle.h"
#include "sim/run/run_outputs.h"
#include "sim/run/run_scenario.h"
#include "sim/scenario/scenario_loader.h"

namespace gearsim::sim {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

std::string Scene(const std::string& name) {
  return std::string(GEARSIM_SOURCE_DIR) + "/scenes/" + name;
}

// The scene with play, no disturbance, and a load kick at 3 s (so a cycle that coexists with
// rest is entered); the cycle measured over the last 1.5 s of the 5 s run.
struct Simulated {
  LimitCycle cycle;
  BacklashPrediction prediction;
};

Simulated SimulateHunting(const std::string& scene, double play_deg, double kick_deg_s,
                          std::vector<std::string> overrides = {}) {
  overrides.push_back(fmt::format("plant.meshes.motor_load.backlash_deg={}", play_deg));
  overrides.push_back("disturbance.volts=0");
  overrides.push_back("plant.load_kick.time_s=3");
  overrides.push_back(fmt::format("plant.load_kick.speed_deg_s={}", kick_deg_s));
  const ScenarioConfig config = LoadScenario(Scene(scene), overrides);
  const RunResult result = RunScenario(config);
  return {DetectLimitCycle(result.recorder.times(), result.recorder.Column("y_deg"), 3.5, 1e-4),
          PredictBacklashCycle(config)};
}

// With a soft elastic contact the gap swings nearly sinusoidally, the describing function's
// hypothesis holds, and its prediction on the sampled-data loop lands on the simulated cycle.
// (Measured: PID k = 20 N m/rad +3 % in frequency, +10 % in amplitude; integral state feedback
// k = 2: -0.4 %, +0.9 %.)
TEST(BacklashPredictionTest, SoftElasticContactCycleMatchesTheSimulation) {
  struct Case {
    const char* scene;
    double stiffness, frequency_tolerance, amplitude_tolerance;
  };
  for (const Case& c :
       {Case{"servo_pid.yaml", 20.0, 0.05, 0.15}, Case{"servo_integral.yaml", 2.0, 0.02, 0.03}}) {
    const Simulated s = SimulateHunting(
        c.scene, 1.0, 20.0,
        {"plant.meshes.motor_load.law=elastic",
         fmt::format("plant.meshes.motor_load.stiffness_Nm_per_rad={}", c.stiffness),
         "plant.meshes.motor_load.damping_Nm_s_per_rad=0.002"});
    ASSERT_TRUE(s.cycle.found) << c.scene << ": " << s.cycle.verdict;
    ASSERT_EQ(s.prediction.cycles.size(), 1u) << c.scene;
    const PredictedCycle& p = s.prediction.cycles[0];
    EXPECT_TRUE(p.stable);
    const double frequency = 1.0 / s.cycle.period_s;
    EXPECT_NEAR(p.frequency_Hz, frequency, c.frequency_tolerance * frequency) << c.scene;
    EXPECT_NEAR(p.output_amplitude_rad * kDeg, s.cycle.first_harmonic,
                c.amplitude_tolerance * s.cycle.first_harmonic)
        << c.scene;
  }
}

// The elastic law's accuracy against its own dt -> 0 limit (docs/model.md section 4): the lab
// PID with 1 deg of play and a contact of 1000 N m/rad (damping 0.002), kicked, its hunting
// period at the physics steps that give w_n dt = 0.65 (the default 1e-4 s), 0.065 and 0.0065.
// At 0.065 the period is within 0.1 % of the finest; at 0.65, the accepted but inaccurate end,
// it is more than 2 % off, and the scene gets a warning. Measured: 0.0056000, 0.0054103 and
// 0.0054093 s (+3.5 %, +0.018 %), peak to peak 0.8405, 0.8424 and 0.8433 deg.
TEST(BacklashPredictionTest, ElasticAccuracy) {
  const std::vector<std::string> elastic = {
      "plant.meshes.motor_load={backlash_deg: 1, law: elastic, stiffness_Nm_per_rad: 1000, "
      "damping_Nm_s_per_rad: 0.002}",
      "disturbance.volts=0", "reference.amplitude_deg=10", "simulation.duration_s=2.5",
      "plant.load_kick={time_s: 1.2, speed_deg_s: 30}"};
  std::vector<double> wn_dt, period;
  for (const char* dt : {"1e-4", "1e-5", "1e-6"}) {
    std::vector<std::string> sets = elastic;
    sets.push_back(std::string("simulation.physics_step_s=") + dt);
    const ScenarioConfig config = LoadScenario(Scene("servo_pid.yaml"), sets);
    wn_dt.push_back(
        config.servo().train.ElasticWnDt(models::Mesh::kMotorLoad, config.time.physics_step_s));
    const RunResult r = RunScenario(config);
    const LimitCycle c =
        DetectLimitCycle(r.recorder.times(), r.recorder.Column("y_deg"), 1.7, 1e-4);
    ASSERT_TRUE(c.found) << dt << ": " << c.verdict;
    period.push_back(c.period_s);
    std::printf("elastic k = 1000: dt %s, w_n dt %.4g, period %.7f s, pp %.6f deg\n", dt,
                wn_dt.back(), c.period_s, c.peak_to_peak);
  }
  EXPECT_NEAR(wn_dt[0], 0.65, 0.01);
  EXPECT_LE(wn_dt[1], models::kAccurateElasticWnDt);  // the bound the warnings use
  EXPECT_NEAR(period[1] / period[2], 1.0, 1e-3);
  EXPECT_GT(std::abs(period[0] / period[2] - 1.0), 0.02);
}

// The loop is piecewise linear in the play (no saturation on the cycle): scaling the play and
// the kick by 2 scales the hunting cycle by 2 and keeps its period, in the simulation and in the
// prediction alike.
TEST(BacklashPredictionTest, RigidHuntingScalesWithThePlay) {
  const Simulated small = SimulateHunting("servo_pid.yaml", 0.5, 10.0),
                  large = SimulateHunting("servo_pid.yaml", 1.0, 20.0);
  ASSERT_TRUE(small.cycle.found) << small.cycle.verdict;
  ASSERT_TRUE(large.cycle.found) << large.cycle.verdict;
  EXPECT_NEAR(large.cycle.first_harmonic / small.cycle.first_harmonic, 2.0, 0.01);
  EXPECT_NEAR(large.cycle.period_s / small.cycle.period_s, 1.0, 0.005);
  ASSERT_EQ(small.prediction.cycles.size(), 1u);
  ASSERT_EQ(large.prediction.cycles.size(), 1u);
  EXPECT_NEAR(large.prediction.cycles[0].output_amplitude_rad /
                  small.prediction.cycles[0].output_amplitude_rad,
              2.0, 1e-6);
  EXPECT_NEAR(large.prediction.cycles[0].frequency_Hz, small.prediction.cycles[0].frequency_Hz,
              1e-9 * small.prediction.cycles[0].frequency_Hz);
  // Rigid contact: the gap swings just past the play (A -> b/2).
  EXPECT_NEAR(large.prediction.cycles[0].gap_amplitude_rad * kDeg, 0.5, 1e-5);
}

// Rigid involute teeth in contact are a dead zone of their computed play: the teeth law's
// describing function is the rigid contact's (k -> oo), the same cycle as the dead zone on that
// play, not "no cycle" from a spring of stiffness 0.
TEST(BacklashPredictionTest, TheTeethLawIsTheRigidContact) {
  const ScenarioConfig teeth = LoadScenario(Scene("servo_pid_teeth.yaml"));
  const double play_rad = teeth.servo().train.motor_load.backlash_rad;
  ASSERT_GT(play_rad, 0.0);
  const ScenarioConfig dead_zone = LoadScenario(
      Scene("servo_pid_backlash.yaml"),
      {fmt::format("plant.meshes.motor_load={{backlash_rad: {}, law: dead_zone}}", play_rad)});
  const BacklashPrediction t = PredictBacklashCycle(teeth), d = PredictBacklashCycle(dead_zone);
  ASSERT_TRUE(t.available && d.available) << t.note << d.note;
  EXPECT_NE(t.note.find("rigid contact"), std::string::npos) << t.note;
  ASSERT_EQ(t.cycles.size(), d.cycles.size());
  ASSERT_FALSE(t.cycles.empty());
  for (std::size_t i = 0; i < t.cycles.size(); ++i) {
    EXPECT_NEAR(t.cycles[i].frequency_Hz / d.cycles[i].frequency_Hz, 1.0, 0.01);
    EXPECT_NEAR(t.cycles[i].output_amplitude_rad / d.cycles[i].output_amplitude_rad, 1.0, 0.01);
    EXPECT_EQ(t.cycles[i].stable, d.cycles[i].stable);
  }
}

TEST(BacklashPredictionTest, NoPlayNoCycleAndOnlyTheServo) {
  const BacklashPrediction none = PredictBacklashCycle(LoadScenario(Scene("servo_pid.yaml")));
  EXPECT_TRUE(none.available);
  EXPECT_TRUE(none.cycles.empty());
  EXPECT_FALSE(PredictBacklashCycle(LoadScenario(Scene("maglev_cascade.yaml"))).available);
}

}  // namespace
}  // namespace gearsim::sim
