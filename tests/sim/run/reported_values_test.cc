// What gearsim prints and records for every shipped scene shows no value below the metric's
// resolution as anything but 0 (docs/model.md section 5): the run's summary lines, its
// metrics.json, and analyze's judgement of the same scene on the linear model.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/support/files.h"

namespace gearsim {
namespace {

namespace fs = std::filesystem;

std::string Output(const std::string& arguments) {
  std::string output;
  FILE* pipe = popen((std::string(GEARSIM_CLI) + " " + arguments + " 2>&1").c_str(), "r");
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe)) output += buffer;
  const int status = pclose(pipe);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) <= 1) << arguments << "\n" << output;
  return output;
}

// The number after `label` on each line that starts with it (after leading spaces).
std::vector<double> NumbersAfter(const std::string& text, const std::string& label) {
  std::vector<double> values;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    const std::size_t start = line.find_first_not_of(' ');
    if (start == std::string::npos || line.compare(start, label.size(), label) != 0) continue;
    values.push_back(std::stod(line.substr(start + label.size())));
  }
  return values;
}

// 0, or at least the resolution: never a round-off printed as data.
void ExpectResolved(double value, double resolution, const std::string& what) {
  EXPECT_TRUE(value == 0.0 || std::abs(value) >= resolution)
      << what << " = " << value << ", below the resolution " << resolution;
}

class ReportedValuesTest : public ::testing::TestWithParam<std::string> {};

TEST_P(ReportedValuesTest, NothingBelowTheResolutionButZero) {
  const testing::ScratchDir scratch;
  const std::string scene = "scenes/" + GetParam();
  const std::string run = Output("run " + scene + " --out " + scratch.path().string());
  const auto m = nlohmann::json::parse(testing::ReadFile(scratch / "metrics.json"));
  const bool servo = m["scenario"]["plant"]["type"] == "servo";
  const std::string unit = servo ? "deg" : "mm";
  const double resolution = m["resolution_" + unit];
  ASSERT_GT(resolution, 0.0);
  // The overshoot's resolution in %: q over the step's size (the scenes step once; the record
  // gives the amplitude in SI units).
  const auto& reference = m["scenario"]["reference"];
  ASSERT_EQ(reference["type"], "step");
  const double si_per_edge = servo ? M_PI / 180.0 : 1e-3;
  const double step_size =
      std::abs(reference[servo ? "amplitude_rad" : "amplitude_m"].get<double>()) / si_per_edge;
  const double overshoot_resolution = step_size > 0.0 ? 100.0 * resolution / step_size : 0.0;
  ExpectResolved(m["overshoot_pct"], overshoot_resolution, "metrics.json overshoot_pct");
  ExpectResolved(m["steady_state_error_" + unit], resolution, "metrics.json steady-state error");
  for (const std::string& text : {run, Output("analyze " + scene)}) {
    for (double v : NumbersAfter(text, "overshoot  "))
      ExpectResolved(v, overshoot_resolution, text);
    for (double v : NumbersAfter(text, "ss error   ")) ExpectResolved(v, resolution, text);
    for (double v : NumbersAfter(text, "spec overshoot_pct")) {
      ExpectResolved(v, overshoot_resolution, text);
    }
    for (double v : NumbersAfter(text, "spec steady_state_error_" + unit)) {
      ExpectResolved(v, resolution, text);
    }
  }
}

std::vector<std::string> ShippedScenes() {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(std::string(GEARSIM_SOURCE_DIR) + "/scenes")) {
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

INSTANTIATE_TEST_SUITE_P(Shipped, ReportedValuesTest, ::testing::ValuesIn(ShippedScenes()),
                         [](const auto& param_info) {
                           return param_info.param.substr(0, param_info.param.size() - 5);
                         });

}  // namespace
}  // namespace gearsim
