// The hunting spec as a run judges it (docs/model.md section 5): the load angle's peak to peak
// over the late window, recomputed here from the record.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "sim/run/run_outputs.h"
#include "sim/run/run_scenario.h"
#include "tests/support/scenes.h"

namespace gearsim::sim {
namespace {

// The lab PID with 1 deg of play, kicked at 3 s as the backlash study kicks it: it hunts.
const std::vector<std::string> kKicked = {"metrics.specs.hunting_pp_deg=0.85",
                                          "plant.load_kick={time_s: 3, speed_deg_s: 20}"};

double PeakToPeakAfter(const RunResult& r, double from_s) {
  const std::vector<double>& t = r.recorder.times();
  const std::vector<double> y = r.recorder.Column("y_deg");
  double low = 1e300, high = -1e300;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < from_s) continue;
    low = std::min(low, y[i]);
    high = std::max(high, y[i]);
  }
  return high - low;
}

const SpecCheck* Check(const Metrics& m, const std::string& name) {
  for (const SpecCheck& c : m.checks) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

TEST(HuntingSpecTest, ARunJudgesTheLoadsPeakToPeakOverTheLateWindow) {
  const ScenarioConfig config = testing::LoadScene("servo_pid_backlash.yaml", kKicked);
  // The default window: min(1.5 s, half of the 4 s after the step).
  EXPECT_EQ(HuntingWindow_s(config.metrics, config.time.duration_s, config.reference.step_time_s()),
            1.5);
  const RunResult r = RunScenario(config);
  ASSERT_TRUE(r.metrics.hunting.has_value());
  EXPECT_TRUE(r.metrics.hunting->found) << r.metrics.hunting->verdict;
  EXPECT_EQ(r.metrics.hunting->peak_to_peak, PeakToPeakAfter(r, 5.0 - 1.5));
  const SpecCheck* check = Check(r.metrics, "hunting_pp_deg");
  ASSERT_NE(check, nullptr);
  EXPECT_EQ(check->value, r.metrics.hunting->peak_to_peak);
  EXPECT_GT(check->value, 0.5);  // the lab PID's cycle, 0.81 deg
  EXPECT_TRUE(check->passed);
  // A tighter bound fails on the same record.
  Metrics tighter = r.metrics;
  Specs specs = config.metrics.specs;
  specs.hunting_pp_deg = 0.5;
  JudgeMetrics(tighter, specs, UnitsOf(config.plant));
  EXPECT_FALSE(Check(tighter, "hunting_pp_deg")->passed);
  EXPECT_FALSE(tighter.passed);
  // metrics.json says what was judged.
  const nlohmann::json j = MetricsJson(config, r);
  EXPECT_EQ(j["hunting_pp_deg"], r.metrics.hunting->peak_to_peak);
  EXPECT_EQ(j["hunting_verdict"], "limit cycle");
}

// Unkicked the lab PID comes to rest on the flank (its cycle coexists with rest); a window of
// its own length moves the judged stretch; without the spec nothing is measured or recorded.
TEST(HuntingSpecTest, RestPassesAndWithoutTheSpecNothingIsRecorded) {
  const RunResult rest = RunScenario(
      testing::LoadScene("servo_pid_backlash.yaml",
                         {"metrics.specs.hunting_pp_deg=0.85", "metrics.hunting_window_s=0.5"}));
  ASSERT_TRUE(rest.metrics.hunting.has_value());
  EXPECT_EQ(rest.metrics.hunting->verdict, "at rest");
  EXPECT_EQ(rest.metrics.hunting->peak_to_peak, PeakToPeakAfter(rest, 4.5));
  EXPECT_LT(rest.metrics.hunting->peak_to_peak, 1e-6);
  const ScenarioConfig plain = testing::LoadScene("servo_pid_backlash.yaml");
  const RunResult r = RunScenario(plain);
  EXPECT_FALSE(r.metrics.hunting.has_value());
  EXPECT_EQ(Check(r.metrics, "hunting_pp_deg"), nullptr);
  EXPECT_FALSE(MetricsJson(plain, r).contains("hunting_pp_deg"));
}

}  // namespace
}  // namespace gearsim::sim
