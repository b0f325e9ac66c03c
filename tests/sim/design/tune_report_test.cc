#include "sim/design/tune_report.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "sim/run/run_outputs.h"
#include "tests/support/files.h"
#include "tests/support/scenes.h"

namespace gearsim::sim {
namespace {

namespace fs = std::filesystem;

// An attenuation binds: its panel is drawn on a log axis, which gnuplot accepts only with every
// offset in graph units. Both images are drawn and the CSV holds one row per front point.
TEST(TuneReportTest, TheTradeOffOfAnAttenuationIsDrawnOnALogAxis) {
  const ScenarioConfig base = testing::LoadScene("maglev_cascade.yaml");
  const TuneRequest request;
  TuneOutcome o{TunableController(base, "", request.span_decades),
                EvaluateLoop(base, request),
                {},
                {},
                {},
                {},
                {},
                {},
                0,
                {}};
  const std::vector<double> values = o.structure.start();
  o.front.push_back({"settling_time_s", "noise_attenuation", 0.03, 4e-4, 1e-5, true, values});
  o.front.push_back({"settling_time_s", "noise_attenuation", 0.09, 2e-5, 1e-5, true, values});
  const testing::ScratchDir scratch;
  EXPECT_EQ(WriteTradeOff(scratch.path(), o), "");
  EXPECT_GT(fs::file_size(scratch / "trade_off.png"), 1000u);
  EXPECT_GT(fs::file_size(scratch / "trade_off.svg"), 1000u);
  // The header and the two rows.
  EXPECT_EQ(testing::Occurrences(testing::ReadFile(scratch / "trade_off.csv"), "\n"), 3u);
}

}  // namespace
}  // namespace gearsim::sim
