#include "sim/analysis.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/sim/test_scenes.h"

namespace gearsim::sim {
namespace {

// The linear analysis of the cascade predicts the step response the nonlinear Bullet run then
// shows (5 um step, no saturation): overshoot and settling agree to a fraction of the run's
// sampling and of the plant's nonlinearity at that amplitude.
TEST(AnalysisTest, CascadePredictionsMatchTheNonlinearRun) {
  const ScenarioConfig config = testing::LoadScene("maglev_cascade.yaml");
  const nlohmann::json a = AnalyzeScenario(config);
  ASSERT_TRUE(a["cascade"]["closed_loop_stable"]);
  const auto& specs = a["cascade"]["specs"];
  const RunResult run = RunScenario(config);
  ASSERT_TRUE(run.metrics.settling_time_s);
  EXPECT_NEAR(double(specs["overshoot_pct"]["value"]), run.metrics.overshoot_pct, 1.0);
  EXPECT_NEAR(double(specs["settling_time_2pct_s"]["value"]), *run.metrics.settling_time_s, 2e-3);
  EXPECT_FALSE(specs["overshoot_pct"]["met"]);  // 43 % against < 37 %
  EXPECT_TRUE(specs["steady_state_error_per_V_of_disturbance"]["met"]);
  std::printf("linear: overshoot %.2f %%, settling(2 %%) %.4f s; run: %.2f %%, %.4f s\n",
              double(specs["overshoot_pct"]["value"]),
              double(specs["settling_time_2pct_s"]["value"]), run.metrics.overshoot_pct,
              *run.metrics.settling_time_s);
}

TEST(AnalysisTest, MaglevStructuralAnswers) {
  const nlohmann::json a = AnalyzeScenario(testing::LoadScene("maglev_cascade.yaml"));
  EXPECT_EQ(a["reachability_rank"], 3);
  EXPECT_EQ(a["observability_rank"]["h"], 3);
  EXPECT_EQ(a["observability_rank"]["i"], 1);
  EXPECT_FALSE(a["velocity_feedback"]["can_stabilize"]);
  EXPECT_NEAR(double(a["open_loop_poles"][0]["re"]), 7.6307606, 1e-6);
  // The inner loop encircles -1 once, as its one unstable open-loop pole requires.
  EXPECT_EQ(a["inner_loop"]["nyquist_encirclements"], 1);
  EXPECT_EQ(a["inner_loop"]["open_loop_rhp_poles"], 1);
  EXPECT_NEAR(double(a["inner_loop"]["stable_gain_bands"][0]["low"]), 0.7906, 1e-4);
}

// The servo with the lab PID: the plant transfer function of SPEC.md and a stable loop.
TEST(AnalysisTest, ServoPlantAndLoop) {
  const nlohmann::json a = AnalyzeScenario(testing::LoadScene("servo_pid.yaml"));
  EXPECT_NEAR(double(a["plant"]["tf_rad_per_V"]["num"][0]), 0.10738, 1e-12);
  EXPECT_NEAR(double(a["plant"]["tf_rad_per_V"]["den"][1]), 0.0115304644, 1e-12);
  EXPECT_EQ(a["observability_rank"]["potentiometer"], 2);
  EXPECT_TRUE(a["loop"]["closed_loop_stable"]);
  EXPECT_EQ(a["loop"]["nyquist_encirclements"], 0);
  ASSERT_EQ(a["loop"]["gain_crossovers"].size(), 1u);
  EXPECT_GT(double(a["loop"]["gain_crossovers"][0]["phase_margin_deg"]), 0.0);
}

}  // namespace
}  // namespace gearsim::sim
