#include "sim/analysis/sampled_run.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sim/analysis/loop_response.h"
#include "sim/run/run_outputs.h"
#include "sim/run/run_scenario.h"
#include "tests/support/scenes.h"

namespace gearsim::sim {
namespace {

// Within the command's range the sampled run (the controller's own code against the ZOH plant)
// and the sampled loop's state-space model (ClosedLoop: the controller's difference equations as
// matrices) are two writings of one linear recursion: they must agree to rounding.
TEST(SampledRunTest, InsideTheLimitsItIsTheSampledLinearLoop) {
  for (const char* scene : {"maglev_cascade.yaml", "servo_pid.yaml"}) {
    // The servo's 50 deg step saturates the lab's amplifier (the D term kicks 8.6 V at 2 deg): 1
    // deg does not, without its 0.5 V load.
    const ScenarioConfig config = testing::LoadScene(
        scene, std::string(scene) == "servo_pid.yaml"
                   ? std::vector<std::string>{"reference.amplitude_deg=1", "disturbance.volts=0"}
                   : std::vector<std::string>{});
    const SampledRun run = RunSampledLoop(config);
    const auto [lowest, highest] = std::minmax_element(run.command.begin(), run.command.end());
    ASSERT_GT(*lowest, run.command_min) << scene;
    ASSERT_LT(*highest, run.command_max) << scene;
    const controllers::SampledLoop& s = LoopOf(config).sampled_closed_loop;
    Eigen::VectorXd z = Eigen::VectorXd::Zero(s.f.rows());
    double largest = 0.0, difference = 0.0;
    for (std::size_t k = 0; k < run.time_s.size(); ++k) {
      const double y = (s.h * z)(0, 0);
      difference = std::max(difference, std::abs(y - run.output[k]));
      largest = std::max(largest, std::abs(y));
      z = s.f * z + s.g.col(0) * run.reference[k];
    }
    EXPECT_LT(difference, 1e-9 * largest) << scene;
  }
}

// Beyond the limits the sampled run clamps as the plant does: the lab's 50 deg step saturates
// the amplifier for as long in both, and the step metrics agree with the Bullet run to the
// physics step's first-order error.
TEST(SampledRunTest, WithTheAmplifierSaturatedItTracksTheBulletRun) {
  const ScenarioConfig config = testing::LoadScene("servo_pid.yaml");
  const Metrics sampled = SampledRunMetrics(config, RunSampledLoop(config));
  const Metrics bullet = RunScenario(config).metrics;
  EXPECT_GT(sampled.saturation_time_s, 0.0);
  EXPECT_NEAR(sampled.saturation_time_s, bullet.saturation_time_s, 0.0015);
  EXPECT_NEAR(*sampled.settling_time_s, *bullet.settling_time_s, 0.003);
  EXPECT_NEAR(sampled.overshoot_pct, bullet.overshoot_pct, 0.05);
  EXPECT_NEAR(sampled.steady_state_error, bullet.steady_state_error, 1e-5);
  EXPECT_NEAR(sampled.control_energy_V2_s / bullet.control_energy_V2_s, 1.0, 0.01);
}

TEST(SampledRunTest, StateFeedbackIsRefused) {
  EXPECT_THROW(RunSampledLoop(testing::LoadScene("servo_feedforward.yaml")), std::invalid_argument);
}

}  // namespace
}  // namespace gearsim::sim
