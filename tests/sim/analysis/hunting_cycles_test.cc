#include "sim/analysis/hunting_cycles.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "models/servo/servo_linear_model.h"
#include "sim/analysis/hunting_map.h"
#include "sim/core/units.h"
#include "sim/run/limit_cycle.h"
#include "sim/run/run_outputs.h"
#include "sim/run/run_scenario.h"
#include "sim/run/simulator.h"
#include "tests/support/scenes.h"

namespace gearsim::sim {
namespace {

using testing::LoadScene;

std::string Mesh(double play_deg, double restitution) {
  return fmt::format(
      "plant.meshes.motor_load={{backlash_deg: {}, law: dead_zone, restitution: {}}}", play_deg,
      restitution);
}

HuntingCycle OnlyCycleOfKick(const ScenarioConfig& config, double kick_deg_s) {
  HuntingSearch search;
  search.kicks_rad_s = {DegToRad(kick_deg_s)};
  const HuntingPrediction p = PredictHuntingCycles(config, search);
  EXPECT_TRUE(p.available) << p.note;
  EXPECT_EQ(p.cycles.size(), 1u);
  EXPECT_EQ(p.kicks.at(0).cycle, 0);
  return p.cycles.empty() ? HuntingCycle{} : p.cycles.front();
}

// The lab PID (forward-Euler D term and integrator, as Simulink runs it) with
// 0.5, 1 and 2 deg of dead-zone play, plastic and e = 0.5, kicked at rest, simulated in Bullet at
// dt = 1e-5 s. A locked predicted cycle has the simulated period in control periods; an unlocked
// one agrees within 0.5 %; the peak to peak (of the sampled load angle) within 1 %. Measured: the
// plastic cycles lock at 54 periods of 1 ms in both, peak to peak within 0.04 %; with e = 0.5
// neither locks, period 0.0234806 s against 0.0234534 s (+0.12 %), peak to peak within 0.07 %.
class HuntingAgreement : public ::testing::TestWithParam<std::tuple<double, double>> {};

TEST_P(HuntingAgreement, TheExactMapPredictsTheBulletCycle) {
  const auto [play_deg, restitution] = GetParam();
  constexpr double kKick_deg_s = 30.0, kKick_s = 1.5, kEnd_s = 4.0, kWindow_s = 1.5;
  const ScenarioConfig config = LoadScene(
      "servo_pid_backlash.yaml",
      {Mesh(play_deg, restitution), "simulation.physics_step_s=1e-5",
       fmt::format("simulation.duration_s={}", kEnd_s), "reference.amplitude_deg=10",
       fmt::format("plant.load_kick={{time_s: {}, speed_deg_s: {}}}", kKick_s, kKick_deg_s)});
  const RunResult run = RunScenario(config);
  const LimitCycle simulated = DetectLimitCycle(run.recorder.times(), run.recorder.Column("y_deg"),
                                                kEnd_s - kWindow_s, 1e-4);
  ASSERT_TRUE(simulated.found) << simulated.verdict;

  const HuntingCycle predicted = OnlyCycleOfKick(config, kKick_deg_s);
  const double ts = config.time.control_period_s;
  if (predicted.locked) {
    EXPECT_TRUE(predicted.newton_converged);
    EXPECT_EQ(predicted.period_control_steps, std::lround(simulated.period_s / ts));
    EXPECT_NEAR(simulated.period_s, predicted.period_control_steps * ts, 1e-3 * ts);
  } else {
    EXPECT_NEAR(predicted.period_s / simulated.period_s, 1.0, 0.005);
  }
  EXPECT_NEAR(RadToDeg(predicted.pp_rad) / simulated.peak_to_peak, 1.0, 0.01);
  // The figures docs/model.md (4b) quotes.
  std::printf(
      "play %.1f deg, e = %.1f: map %s period %.7f s, pp %.6f deg; Bullet %.7f s, %.6f deg\n",
      play_deg, restitution, predicted.locked ? "locked" : "unlocked", predicted.period_s,
      RadToDeg(predicted.pp_rad), simulated.period_s, simulated.peak_to_peak);
  EXPECT_FALSE(predicted.saturates);
  EXPECT_TRUE(predicted.stable);
  // Each half period the load crosses the play once and meets a flank: two impacts a period.
  EXPECT_NEAR(predicted.impacts_per_period, 2.0, 0.01);
}

INSTANTIATE_TEST_SUITE_P(LabPid, HuntingAgreement,
                         ::testing::Combine(::testing::Values(0.5, 1.0, 2.0),
                                            ::testing::Values(0.0, 0.5)));

// Between the control instants the load moves on: its continuous peak to peak (the map's
// closed form, turning points found as events are) is what a simulation sampled at every physics
// step shows. The lab PID with 1 deg of plastic play, kicked as above, in Bullet at dt = 1e-6 s
// with the load angle read after every step of the last 0.5 s: within 0.1 %. Measured: the map
// 0.8247713 deg continuous against 0.8091251 deg at the instants (+1.93 %).
TEST(HuntingMapTest, TheContinuousPeakToPeakIsTheFineStepRuns) {
  constexpr double kKick_deg_s = 30.0, kKick_s = 1.2, kEnd_s = 2.5, kWindow_s = 0.5;
  const ScenarioConfig config = LoadScene(
      "servo_pid_backlash.yaml",
      {Mesh(1.0, 0.0), "simulation.physics_step_s=1e-6",
       fmt::format("simulation.duration_s={}", kEnd_s), "reference.amplitude_deg=10",
       fmt::format("plant.load_kick={{time_s: {}, speed_deg_s: {}}}", kKick_s, kKick_deg_s)});
  Simulator simulator(config);
  double low = INFINITY, high = -INFINITY;
  simulator.SetFrameHook(config.time.physics_step_s, [&](double t) {
    if (t < kEnd_s - kWindow_s) return;
    double x[2];
    simulator.plant().TrueState(x);
    low = std::min(low, x[0]);
    high = std::max(high, x[0]);
  });
  simulator.Run();
  const HuntingCycle predicted = OnlyCycleOfKick(config, kKick_deg_s);
  ASSERT_TRUE(predicted.locked);
  const double simulated = RadToDeg(high - low);
  std::printf("continuous pp: map %.7f deg (at the instants %.7f), Bullet at 1e-6 s %.7f deg\n",
              RadToDeg(predicted.pp_continuous_rad), RadToDeg(predicted.pp_rad), simulated);
  EXPECT_NEAR(RadToDeg(predicted.pp_continuous_rad) / simulated, 1.0, 1e-3);
  EXPECT_GT(predicted.pp_continuous_rad, predicted.pp_rad * 1.005);  // the instants miss the peaks
}

// With a play of b -> 0 the map is the rigid loop: the sampled-data linear model of
// docs/model.md (ZOH of A = [[0, 1], [0, a]] in closed form) under the PID written out in
// Simulink's filter-state form, started from the speed a kicked load shares with the motor side
// (momentum kept by the plastic impact). The play then only shifts the angle by about b.
TEST(HuntingMapTest, WithoutPlayItIsTheSampledLinearLoop) {
  const ScenarioConfig config =
      LoadScene("servo_pid_backlash.yaml", {Mesh(1e-7, 0.0), "disturbance.type=none"});
  const HuntingMap map(config);
  constexpr double kKick_rad_s = 0.5;
  LoopState s = map.Rest(+1);
  s.plant(3) += kKick_rad_s;

  const models::ServoLinearModel m = models::LinearizeServo(config.servo());
  const models::SidesOfMotorLoad sides = models::InertiasAcrossMotorLoad(config.servo().train);
  const double ts = config.time.control_period_s, a = m.a_per_s, b = m.b_rad_per_V_s2;
  const double ea = std::exp(a * ts);
  const auto& pid = config.controller.pid;
  double theta = 0.0, w = kKick_rad_s * sides.driven_kg_m2 / m.j_eq_kg_m2;
  double integral = 0.0, filter = 0.0, largest = 0.0, worst = 0.0;
  for (int k = 0; k < 400; ++k) {
    const double e = -theta;
    if (k == 0) filter = e;
    const double u = pid.kp * e + integral + pid.kd * (e - filter) / pid.derivative_filter_s;
    filter += ts * (e - filter) / pid.derivative_filter_s;
    integral += ts * pid.ki * e;
    const double next_theta = theta + (ea - 1.0) / a * w + b * (ea - 1.0 - a * ts) / (a * a) * u;
    w = ea * w + b * (ea - 1.0) / a * u;
    theta = next_theta;
    s = map.Step(s);
    worst = std::max(worst, std::abs(HuntingMap::Output(s) - theta));
    largest = std::max(largest, std::abs(theta));
  }
  EXPECT_GT(largest, 1e-4);  // the kick moved the load by a measurable angle
  EXPECT_LT(worst, 1e-6 * largest + 2.0 * DegToRad(1e-7));  // measured 1.2e-9 rad, 0.7 b
}

// The loop with play is positively homogeneous: every state, and the play, times c is again a
// solution (the modes are linear, the flanks at +-b/2, no limit reached). So the cycle for four
// times the play, started by four times the kick, is the same cycle four times as large.
TEST(HuntingMapTest, TheCycleScalesWithThePlay) {
  const HuntingCycle small =
      OnlyCycleOfKick(LoadScene("servo_pid_backlash.yaml", {Mesh(0.5, 0.0)}), 10.0);
  const HuntingCycle large =
      OnlyCycleOfKick(LoadScene("servo_pid_backlash.yaml", {Mesh(2.0, 0.0)}), 40.0);
  ASSERT_TRUE(small.locked && large.locked);
  EXPECT_EQ(small.period_control_steps, large.period_control_steps);
  EXPECT_NEAR(large.pp_rad / small.pp_rad, 4.0, 1e-9);
  EXPECT_NEAR(large.first_harmonic_rad / small.first_harmonic_rad, 4.0, 1e-9);
  ASSERT_EQ(small.multipliers.size(), large.multipliers.size());
  EXPECT_NEAR(std::abs(large.multipliers[0]), std::abs(small.multipliers[0]), 1e-6);
}

// The largest multiplier is how fast the map itself pulls a perturbed orbit back: perturb the
// cycle's state, iterate, and the distance to the orbit (at the same phase) shrinks by |mu_1|
// per period once the faster directions have died out.
TEST(HuntingMapTest, TheLargestMultiplierIsTheObservedContraction) {
  const ScenarioConfig config = LoadScene("servo_pid_backlash.yaml");
  const HuntingMap map(config);
  HuntingSearch search;
  search.kicks_rad_s = {DegToRad(30.0)};
  const HuntingPrediction p = PredictHuntingCycles(config, search);
  ASSERT_EQ(p.cycles.size(), 1u);
  const HuntingCycle& c = p.cycles.front();
  ASSERT_TRUE(c.locked);
  const double mu = std::abs(c.multipliers.front());
  EXPECT_GT(mu, 0.1);
  EXPECT_LT(mu, 1.0);
  LoopState perturbed = c.state;
  perturbed.controller(0) += 1e-6;  // the integrator, volts
  std::vector<double> distance;
  for (int round = 0; round < 8; ++round) {
    for (int k = 0; k < c.period_control_steps; ++k) perturbed = map.Step(perturbed);
    distance.push_back(std::abs(HuntingMap::Output(perturbed) - HuntingMap::Output(c.state)));
  }
  // From the 4th to the 8th period: four periods of the slowest direction alone.
  EXPECT_NEAR(std::pow(distance[7] / distance[3], 0.25), mu, 0.01 * mu);  // 0.5258 vs 0.5272
}

// A rest and a cycle coexist, and where a load kick from rest ends is where
// the map says, kick by kick, in Bullet too. The lab PID with 1 deg of plastic play and load
// friction 3e-3 N m s/rad rests after its step; a kick of 10 deg/s either way starts a slow small
// cycle, one of 1000 deg/s saturates the amplifier and the loop comes back to rest.
TEST(HuntingBasinsTest, EachKickEndsWhereTheMapSays) {
  const std::vector<std::string> sets = {Mesh(1.0, 0.0), "plant.load_friction_Nm_s_per_rad=3e-3"};
  const std::vector<double> kicks_deg_s = {10.0, -10.0, 1000.0, -1000.0};
  HuntingSearch search;
  for (double k : kicks_deg_s) search.kicks_rad_s.push_back(DegToRad(k));
  const HuntingPrediction p =
      PredictHuntingCycles(LoadScene("servo_pid_backlash.yaml", sets), search);
  ASSERT_TRUE(p.available) << p.note;
  int rests = 0;
  for (std::size_t i = 0; i < kicks_deg_s.size(); ++i) {
    constexpr double kKick_s = 3.0, kEnd_s = 10.0;
    std::vector<std::string> run_sets = sets;
    run_sets.push_back(fmt::format("simulation.duration_s={}", kEnd_s));
    run_sets.push_back(
        fmt::format("plant.load_kick={{time_s: {}, speed_deg_s: {}}}", kKick_s, kicks_deg_s[i]));
    const RunResult run = RunScenario(LoadScene("servo_pid_backlash.yaml", run_sets));
    const LimitCycle late =
        DetectLimitCycle(run.recorder.times(), run.recorder.Column("y_deg"), kEnd_s - 3.0, 1e-4);
    const bool map_rests = p.kicks[i].cycle == KickOutcome::kRest;
    rests += map_rests;
    EXPECT_EQ(map_rests, late.verdict == "at rest") << kicks_deg_s[i] << " deg/s: " << late.verdict;
    EXPECT_EQ(!map_rests, late.found) << kicks_deg_s[i] << " deg/s: " << late.verdict;
  }
  EXPECT_EQ(rests, 2);  // both outcomes occur: the basins are not one
}

}  // namespace
}  // namespace gearsim::sim
