#include "sim/study/study.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "sim/core/errors.h"
#include "tests/support/files.h"

namespace gearsim::sim {
namespace {

namespace fs = std::filesystem;

TEST(StudyTest, PlayRangesAreInclusiveAndExact) {
  const std::vector<double> v = ParsePlayRange("0:2:0.1");
  ASSERT_EQ(v.size(), 21u);
  EXPECT_EQ(v[3], 0.3);
  EXPECT_EQ(v.back(), 2.0);
  EXPECT_EQ(ParsePlayRange("1:1:0.5"), std::vector<double>{1.0});
  for (const char* bad : {"0:2", "2:0:0.1", "0:2:0", "-1:2:0.5", "0:2:0.1x", "a:b:c"}) {
    EXPECT_THROW(ParsePlayRange(bad), ConfigError) << bad;
  }
}

// The whole command on a small study: its report, table, data, scripts and plots; rerun, it
// finds every run done and writes the same files.
TEST(StudyTest, WritesTheReportAndIsResumable) {
  const testing::ScratchDir scratch;
  const fs::path out = scratch / "study";
  const std::string command = fmt::format(
      "cd {} && {} study backlash --controllers pid,integral --play-deg 0:1:1 -j 2 "
      "--set simulation.duration_s=3 --window-s 1 --out {} > {}/stdout.txt 2>&1",
      GEARSIM_SOURCE_DIR, GEARSIM_CLI, out.string(), scratch.path().string());
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const std::string summary = testing::ReadFile(out / "summary.csv");
  EXPECT_EQ(std::count(summary.begin(), summary.end(), '\n'), 5);  // header + 2 x 2
  const std::string report = testing::ReadFile(out / "report.md");
  for (const char* part : {"## servo_pid", "## servo_integral", "| 0 | ", "| 1 | ",
                           "Describing function", "![settling time](plots/settling_time.png)"}) {
    EXPECT_NE(report.find(part), std::string::npos) << part;
  }
  for (const char* plot : {"settling_time", "overshoot", "steady_state_error",
                           "limit_cycle_amplitude", "limit_cycle_frequency", "step_servo_pid"}) {
    EXPECT_TRUE(fs::exists(out / "plots" / (std::string(plot) + ".gp"))) << plot;
    EXPECT_EQ(testing::ReadFile(out / "plots" / (std::string(plot) + ".png")).substr(1, 3), "PNG")
        << plot;
    EXPECT_NE(testing::ReadFile(out / "plots" / (std::string(plot) + ".svg")).find("<svg"),
              std::string::npos)
        << plot;
  }
  // The integral controller hunts at 1 deg of play; the table shows the cycle and the DF.
  EXPECT_NE(summary.find("servo_integral,1,ok,,"), std::string::npos) << summary;
  const auto results = fs::directory_iterator(out / "runs" / "servo_pid" / "runs");
  const fs::path one = results->path();
  const auto written = fs::last_write_time(one);
  ASSERT_EQ(std::system(command.c_str()), 0);
  EXPECT_EQ(fs::last_write_time(one), written);  // not rerun
  EXPECT_EQ(testing::ReadFile(out / "summary.csv"), summary);
  EXPECT_EQ(testing::ReadFile(out / "report.md"), report);
}

// --video-worst: the worst case (here the only one, a hunting integral loop) as an MP4.
TEST(StudyTest, ExportsTheWorstCaseVideo) {
  const testing::ScratchDir scratch;
  const fs::path out = scratch / "study";
  const std::string command = fmt::format(
      "cd {} && {} study backlash --controllers integral --play-deg 1:1:1 -j 1 "
      "--set simulation.duration_s=2.5 --window-s 1 --video-worst --out {} > /dev/null 2>&1",
      GEARSIM_SOURCE_DIR, GEARSIM_CLI, out.string());
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const std::string video = testing::ReadFile(out / "worst.mp4");
  ASSERT_GT(video.size(), 1000u);
  EXPECT_EQ(video.substr(4, 4), "ftyp");
  EXPECT_NE(
      testing::ReadFile(out / "report.md").find("Worst case: servo_integral at 1 deg of play"),
      std::string::npos);
}

// Every conclusion of a report comes from its own sweep: with elastic impacts (e = 0.5) the report
// names that restitution and does not explain a disagreement by plastic impacts.
TEST(StudyTest, ConclusionsComeFromTheSweepThatRan) {
  const testing::ScratchDir scratch;
  const fs::path out = scratch / "study";
  const std::string command = fmt::format(
      "cd {} && {} study backlash --controllers integral --play-deg 1:1:1 -j 2 "
      "--set simulation.duration_s=2.5 --set plant.meshes.motor_load.restitution=0.5 "
      "--window-s 1 --out {} > /dev/null 2>&1",
      GEARSIM_SOURCE_DIR, GEARSIM_CLI, out.string());
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const std::string report = testing::ReadFile(out / "report.md");
  ASSERT_NE(report.find("## servo_integral"), std::string::npos) << report;
  // The DF misses this cycle too (its rigid limit ignores restitution): the report says so, with
  // the restitution that ran.
  EXPECT_NE(report.find("Where they disagree"), std::string::npos) << report;
  EXPECT_NE(report.find("restitution e = 0.5"), std::string::npos) << report;
  EXPECT_EQ(report.find("plastic"), std::string::npos) << report;
  EXPECT_EQ(report.find("e = 0)"), std::string::npos) << report;
}

TEST(StudyTest, BadOptionsFailCleanly) {
  const testing::ScratchDir scratch;
  const std::string command =
      fmt::format("cd {} && {} study backlash --controllers pid --play-deg 0:1 --out {} > {} 2>&1",
                  GEARSIM_SOURCE_DIR, GEARSIM_CLI, (scratch / "study").string(),
                  (scratch / "output.txt").string());
  EXPECT_EQ(WEXITSTATUS(std::system(command.c_str())), 2);
  EXPECT_NE(testing::ReadFile(scratch / "output.txt").find("--play-deg 0:1"), std::string::npos);
  EXPECT_FALSE(fs::exists(scratch / "study"));
}

}  // namespace
}  // namespace gearsim::sim
