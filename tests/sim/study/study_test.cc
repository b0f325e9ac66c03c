#include "sim/study/study.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "sim/core/errors.h"

namespace gearsim::sim {
namespace {

namespace fs = std::filesystem;

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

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
  const fs::path out = fs::temp_directory_path() / "gearsim_study_test";
  fs::remove_all(out);
  const std::string command = fmt::format(
      "cd {} && {} study backlash --controllers pid,integral --play-deg 0:1:1 -j 2 "
      "--set simulation.duration_s=3 --window-s 1 --out {} > {}/stdout.txt 2>&1",
      GEARSIM_SOURCE_DIR, GEARSIM_CLI, out.string(), fs::temp_directory_path().string());
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const std::string summary = Read(out / "summary.csv");
  EXPECT_EQ(std::count(summary.begin(), summary.end(), '\n'), 5);  // header + 2 x 2
  const std::string report = Read(out / "report.md");
  for (const char* part : {"## servo_pid", "## servo_integral", "| 0 | ", "| 1 | ",
                           "Describing function", "![settling time](plots/settling_time.png)"}) {
    EXPECT_NE(report.find(part), std::string::npos) << part;
  }
  for (const char* plot : {"settling_time", "overshoot", "steady_state_error",
                           "limit_cycle_amplitude", "limit_cycle_frequency", "step_servo_pid"}) {
    EXPECT_TRUE(fs::exists(out / "plots" / (std::string(plot) + ".gp"))) << plot;
    EXPECT_EQ(Read(out / "plots" / (std::string(plot) + ".png")).substr(1, 3), "PNG") << plot;
    EXPECT_NE(Read(out / "plots" / (std::string(plot) + ".svg")).find("<svg"), std::string::npos)
        << plot;
  }
  // The integral controller hunts at 1 deg of play; the table shows the cycle and the DF.
  EXPECT_NE(summary.find("servo_integral,1,ok,,"), std::string::npos) << summary;
  const auto results = fs::directory_iterator(out / "runs" / "servo_pid" / "runs");
  const fs::path one = results->path();
  const auto written = fs::last_write_time(one);
  ASSERT_EQ(std::system(command.c_str()), 0);
  EXPECT_EQ(fs::last_write_time(one), written);  // not rerun
  EXPECT_EQ(Read(out / "summary.csv"), summary);
  EXPECT_EQ(Read(out / "report.md"), report);
}

// --video-worst: the worst case (here the only one, a hunting integral loop) as an MP4.
TEST(StudyTest, ExportsTheWorstCaseVideo) {
  const fs::path out = fs::temp_directory_path() / "gearsim_study_video_test";
  fs::remove_all(out);
  const std::string command = fmt::format(
      "cd {} && {} study backlash --controllers integral --play-deg 1:1:1 -j 1 "
      "--set simulation.duration_s=2.5 --window-s 1 --video-worst --out {} > /dev/null 2>&1",
      GEARSIM_SOURCE_DIR, GEARSIM_CLI, out.string());
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const std::string video = Read(out / "worst.mp4");
  ASSERT_GT(video.size(), 1000u);
  EXPECT_EQ(video.substr(4, 4), "ftyp");
  EXPECT_NE(Read(out / "report.md").find("Worst case: servo_integral at 1 deg of play"),
            std::string::npos);
}

TEST(StudyTest, BadOptionsFailCleanly) {
  const std::string command = fmt::format(
      "cd {} && {} study backlash --controllers pid --play-deg 0:1 --out /tmp/gearsim_study_bad "
      "> /tmp/gearsim_study_bad.txt 2>&1",
      GEARSIM_SOURCE_DIR, GEARSIM_CLI);
  EXPECT_EQ(WEXITSTATUS(std::system(command.c_str())), 2);
  EXPECT_NE(Read("/tmp/gearsim_study_bad.txt").find("--play-deg 0:1"), std::string::npos);
  EXPECT_FALSE(fs::exists("/tmp/gearsim_study_bad/report.md"));
}

}  // namespace
}  // namespace gearsim::sim
