// Tuning that sees the backlash: the hunting spec held on the exact map for every candidate and
// proven in Bullet (docs/model.md sections 5 and 5a).

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "sim/analysis/hunting_cycles.h"
#include "sim/design/tune_report.h"
#include "sim/design/tune_verify.h"
#include "sim/design/tuner.h"
#include "sim/run/run_scenario.h"
#include "sim/scenario/scenario_loader.h"
#include "tests/support/scenes.h"

namespace gearsim::sim {
namespace {

const TuneTarget* Find(const LoopEvaluation& e, const std::string& name) {
  for (const TuneTarget& t : e.targets) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

// The tuner's cheaper evaluation (no cycle classification, 2 s + 1 s from three starts) gives the
// lab PID the peak to peak of the cycle `analyze` finds and refines.
TEST(HuntingTuneTest, TheSwingTheTunerSeesIsTheMapsCycle) {
  const ScenarioConfig config =
      testing::LoadScene("servo_pid_backlash.yaml", {"metrics.specs.hunting_pp_deg=0.85"});
  const HuntingPrediction p = PredictHuntingCycles(config);
  ASSERT_NE(p.largest_attracting(), nullptr);
  const double swing = HuntingSwing_deg(config, TunerHuntingSearch(config));
  EXPECT_NEAR(swing / RadToDeg(p.largest_attracting()->pp_rad), 1.0, 1e-4);
  const LoopEvaluation evaluation = EvaluateLoop(config, TuneRequest{});
  const TuneTarget* t = Find(evaluation, "hunting_pp_deg");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->value, swing);
  EXPECT_TRUE(t->met());  // 0.809 <= 0.85
}

// The done-when of the hunting spec, with the default search: the tuned PID meets the step specs
// and the hunting bound on the map, and in Bullet: the scene's step, and the step kicked at 3 s by
// 20 deg/s on the load (the backlash study's kick, before the 1.5 s late window), whose late
// window's peak to peak is at most 0.85 deg and the map's value to 1 %.
TEST(HuntingTuneTest, TheBacklashAwarePidHoldsTheHuntingSpecInBullet) {
  const ScenarioConfig base =
      testing::LoadScene("servo_pid_backlash.yaml", {"metrics.specs.hunting_pp_deg=0.85"});
  const TuneRequest request;
  const TuneOutcome o = Tune(base, request, nullptr);
  ASSERT_TRUE(o.best.met);
  const TuneTarget* hunting = Find(o.best.evaluation, "hunting_pp_deg");
  ASSERT_NE(hunting, nullptr);
  EXPECT_LE(hunting->value, 0.85);
  const std::string yaml = TunedScene(base, o, TuneReport(base, request, o));
  const Verification v = VerifyTuned(base, yaml, "tuned.yaml", o, 1.0);
  EXPECT_TRUE(v.tuned_passed) << VerificationReport(base, o, v);
  const VerifyPair* kicked = nullptr;
  for (const VerifyPair& p : v.pairs) {
    if (p.kicked) kicked = &p;
  }
  ASSERT_NE(kicked, nullptr);
  EXPECT_EQ(kicked->overrides[0], "plant.load_kick={time_s: 3, speed_deg_s: 20}");
  ASSERT_TRUE(kicked->tuned.metrics.hunting.has_value());
  const double pp = kicked->tuned.metrics.hunting->peak_to_peak;
  EXPECT_LE(pp, 0.85);
  EXPECT_NEAR(pp / hunting->value, 1.0, 0.01);
  // The written scene, run as it is, passes its step specs.
  const RunResult again = RunScenario(LoadScenarioText(yaml, "tuned.yaml"));
  EXPECT_TRUE(again.metrics.passed);
}

// A bound below any PID's cycle with this play: the tuner says the hunting spec binds, gives the
// smallest cycle it reached with the step specs held, and traces the trade-off against each.
TEST(HuntingTuneTest, AnUnreachableHuntingBoundBinds) {
  const ScenarioConfig base =
      testing::LoadScene("servo_pid_backlash.yaml", {"metrics.specs.hunting_pp_deg=0.1"});
  TuneRequest request;
  request.searches = 2;
  request.scan_points = 32;
  request.evaluations_per_search = 150;
  request.front_points = 2;
  const TuneOutcome o = Tune(base, request, nullptr);
  EXPECT_FALSE(o.best.met);
  const BindingSpec* binding = nullptr;
  for (const BindingSpec& b : o.binding) {
    if (b.name == "hunting_pp_deg") binding = &b;
  }
  ASSERT_NE(binding, nullptr);
  ASSERT_TRUE(binding->best.has_value());
  EXPECT_GT(*binding->best, 0.1);
  int traced = 0;
  for (const FrontPoint& f : o.front) traced += f.binding == "hunting_pp_deg";
  EXPECT_EQ(traced, 2 * request.front_points);  // against the settling time and the overshoot
}

}  // namespace
}  // namespace gearsim::sim
