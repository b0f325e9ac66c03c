// The gearsim binary end to end: exit codes, outputs, and nothing written on bad input.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/support/files.h"

namespace {

namespace fs = std::filesystem;

struct Result {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

Result RunCli(const std::string& arguments) {
  const std::string command = std::string(GEARSIM_CLI) + " " + arguments + " 2>&1";
  Result result;
  FILE* pipe = popen(command.c_str(), "r");
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe)) result.output += buffer;
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(CliTest, RunWritesTimeSeriesAndMetrics) {
  const gearsim::testing::ScratchDir scratch;
  const fs::path out = scratch / "run";
  const Result r = RunCli("run scenes/servo_pid.yaml --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("settling"), std::string::npos);
  const auto metrics = nlohmann::json::parse(ReadFile(out / "metrics.json"));
  for (const char* key :
       {"rise_time_s", "settling_time_s", "overshoot_pct", "steady_state_error_deg", "iae", "ise",
        "saturation_time_s", "peak_current_A", "scenario", "gearsim_version", "input_hash"}) {
    EXPECT_TRUE(metrics.contains(key)) << key;
  }
  EXPECT_EQ(metrics["scenario"]["controller"]["type"], "pid");
  const std::string csv = ReadFile(out / "timeseries.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')).find("t_s,r_rad,y_rad"), 0u);
  EXPECT_NE(csv.find("motor_load.contact"), std::string::npos);
  // 5 s at 1 ms: 5001 rows plus the header.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5002);
}

TEST(CliTest, TwoProcessesWriteByteIdenticalCsv) {
  const gearsim::testing::ScratchDir scratch;
  const fs::path a = scratch / "det_a", b = scratch / "det_b";
  ASSERT_EQ(RunCli("run scenes/servo_pid_backlash.yaml -q --out " + a.string()).exit_code, 0);
  ASSERT_EQ(RunCli("run scenes/servo_pid_backlash.yaml -q --out " + b.string()).exit_code, 0);
  EXPECT_EQ(ReadFile(a / "timeseries.csv"), ReadFile(b / "timeseries.csv"));
  EXPECT_EQ(ReadFile(a / "metrics.json"), ReadFile(b / "metrics.json"));
}

TEST(CliTest, BadScenarioExitsTwoAndWritesNothing) {
  const gearsim::testing::ScratchDir scratch;
  const fs::path out = scratch / "bad";
  const Result r = RunCli("run tests/data/bad/unknown_key.yaml --out " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.output.rfind("error: tests/data/bad/unknown_key.yaml:", 0), 0u) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliTest, BadOverrideExitsTwoAndWritesNothing) {
  const gearsim::testing::ScratchDir scratch;
  const fs::path out = scratch / "bad_set";
  const Result r =
      RunCli("run scenes/servo_pid.yaml --set controller.kp=fast --out " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find(
                "--set controller.kp=fast: controller.kp: expected a finite number, got 'fast'"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliTest, DivergedRunExitsThreeAndWritesNothing) {
  const gearsim::testing::ScratchDir scratch;
  const fs::path out = scratch / "diverged";
  const Result r = RunCli(
      "run --set plant.amplifier.limit_V=1000 --set plant.motor.torque_constant_Nm_per_A=1e-3 "
      "--set 'controller={type: transfer_function, tf: {num: [-1000], den: [1]}}' "
      "scenes/servo_pid.yaml "
      "--out " +
      out.string());
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_EQ(r.output.rfind("simulation failed: t = 1.", 0), 0u) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliTest, AnalyzePrintsAReportAndJson) {
  const Result text = RunCli("analyze scenes/maglev_cascade.yaml");
  ASSERT_EQ(text.exit_code, 0) << text.output;
  EXPECT_NE(text.output.find("velocity feedback v = K h' can stabilize it: no"), std::string::npos);
  const Result json = RunCli("analyze scenes/servo_pid.yaml --json");
  ASSERT_EQ(json.exit_code, 0) << json.output;
  EXPECT_TRUE(nlohmann::json::parse(json.output).contains("loop"));
}

// The number after `label` on the line that has it.
double NumberAfter(const std::string& text, const std::string& label) {
  const std::size_t at = text.find(label);
  EXPECT_NE(at, std::string::npos) << label << " not in:\n" << text;
  return at == std::string::npos ? NAN : std::stod(text.substr(at + label.size()));
}

// design --write-scene --verify: the written scene runs on its own, and the run judges the specs.
TEST(CliTest, DesignWritesASceneAndVerifiesIt) {
  const gearsim::testing::ScratchDir scratch;
  const fs::path dir = scratch / "design";
  fs::create_directories(dir);
  const fs::path scene = dir / "integral.yaml";
  const Result r = RunCli("design integral --write-scene " + scene.string() + " --verify");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("overall    PASS"), std::string::npos) << r.output;
  const Result again = RunCli("run -q " + scene.string() + " --out " + (dir / "run").string());
  EXPECT_EQ(again.exit_code, 0) << again.output;
}

// Feedforward cannot reject d: --verify fails (exit 1) and the run's steady-state error is the
// one the design predicted from the sampled linear loop.
TEST(CliTest, DesignPlacePredictsTheRunsSteadyStateError) {
  const Result r = RunCli("design place --verify");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const double predicted = NumberAfter(r.output, "final error r - y_ss = ");
  const double measured = NumberAfter(r.output, "ss error   ");
  EXPECT_NEAR(measured, predicted, 1e-5 * std::abs(predicted)) << r.output;
  EXPECT_GT(std::abs(predicted), 2.5);  // outside the +-5 % band of the 50 deg step
}

// The frequency method's defaults miss their own specs in the real loop (36.6 % overshoot
// against 5 %): the verdict says so with exit 1, and points to what to try.
TEST(CliTest, DesignPidThatMissesItsSpecsSaysWhatToTry) {
  const Result r = RunCli("design pid --verify");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_GT(NumberAfter(r.output, "overshoot  "), 5.0) << r.output;
  EXPECT_NE(r.output.find("overall    FAIL\nhint       "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--retune"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("gearsim design tune SCENE"), std::string::npos) << r.output;
}

// An elastic contact stable at the physics step but too stiff for it to be accurate runs, with a
// warning naming the key, w_n dt and the step that would resolve it; the summary gives w_n dt.
TEST(CliTest, AnInaccurateElasticContactRunsWithAWarning) {
  const gearsim::testing::ScratchDir scratch;
  const std::string set =
      "plant.meshes.motor_load={backlash_deg: 1, law: elastic, stiffness_Nm_per_rad: 1000}";
  const Result r = RunCli("run scenes/servo_pid.yaml --set simulation.duration_s=1.5 --set '" +
                          set + "' --out " + (scratch / "run").string());
  EXPECT_LE(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("warning: --set " + set +
                          ": plant.meshes.motor_load.stiffness_Nm_per_rad: w_n dt = 0.654 at "
                          "physics_step_s = 0.0001 is stable (below 1) but not accurate"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("elastic    motor_load: w_n dt = 0.654 "), std::string::npos);
  const Result fine = RunCli(
      "run scenes/servo_pid.yaml --set simulation.duration_s=1.5 --set "
      "simulation.physics_step_s=1e-5 --set '" +
      set + "' --out " + (scratch / "fine").string());
  EXPECT_EQ(fine.output.find("warning:"), std::string::npos) << fine.output;
}

TEST(CliTest, DesignRejectsABadOptionAndWritesNothing) {
  const gearsim::testing::ScratchDir scratch;
  const fs::path dir = scratch / "design_bad";
  fs::create_directories(dir);
  const fs::path scene = dir / "pid.yaml";
  const Result r = RunCli("design pid --alpha 0.5 --write-scene " + scene.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(r.output, "error: gearsim design: --alpha: in [1/10, 1/3] (docs/model.md), got 0.5\n");
  EXPECT_FALSE(fs::exists(scene));
}

// The maglev exam's four specs with two roll-off poles added to C1: the tuned scene meets each of
// them in Bullet (the step's settling and overshoot, the input sine and the sensor sine at the
// bands' worst frequencies), and runs on its own.
TEST(CliTest, TuneMeetsTheExamSpecsInBullet) {
  const gearsim::testing::ScratchDir scratch;
  const fs::path scene = scratch / "tune" / "maglev_tuned.yaml";
  const Result r = RunCli(
      "design tune scenes/maglev_cascade.yaml --structure cascade:1/3,2/2 "
      "--searches 4 --scan 128 --verify --write-scene " +
      scene.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("result     every spec met on the loop as it runs"), std::string::npos);
  EXPECT_EQ(gearsim::testing::Occurrences(r.output, " PASS\n"), 4) << r.output;
  EXPECT_EQ(gearsim::testing::Occurrences(r.output, " FAIL\n"), 0) << r.output;
  EXPECT_NE(r.output.find("verdict: the tuned controller meets every spec"), std::string::npos);
  const Result again = RunCli("run " + scene.string() + " --out " + (scratch / "run").string());
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("overall    PASS"), std::string::npos) << again.output;
}

// A settling time of one control period: exit 1, the spec named as binding, and the trade-off
// written, each row's settling time above the impossible limit.
TEST(CliTest, TuneNamesTheBindingSpecAndWritesTheTradeOff) {
  const gearsim::testing::ScratchDir scratch;
  const fs::path out = scratch / "trade";
  const Result r = RunCli(
      "design tune scenes/maglev_cascade.yaml --set metrics.specs.settling_time_s=0.0001 "
      "--structure cascade:1/3,2/2 --searches 3 --scan 64 --evaluations 300 --out " +
      out.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("binding    settling_time_s: without it the others are met"),
            std::string::npos)
      << r.output;
  const std::string csv = ReadFile(out / "trade_off.csv");
  EXPECT_EQ(gearsim::testing::Occurrences(csv, "\n"), 1 + 3 * 7) << csv;
  std::istringstream rows(csv);
  std::string row;
  std::getline(rows, row);
  while (std::getline(rows, row)) {
    const std::size_t at = row.find(",settling_time_s,");
    ASSERT_NE(at, std::string::npos) << row;
    const double settling = std::stod(row.substr(at + 17));
    EXPECT_GT(settling, 0.0001) << row;
    EXPECT_LT(settling, 0.1) << row;  // settled, in the 0.1 s after the step
  }
  EXPECT_GT(fs::file_size(out / "trade_off.png"), 1000u);
}

TEST(CliTest, TuneRejectsABadStructureAndWritesNothing) {
  const gearsim::testing::ScratchDir scratch;
  const fs::path scene = scratch / "bad_tune.yaml";
  const Result r = RunCli(
      "design tune scenes/maglev_cascade.yaml --structure cascade:9/1,2/2 "
      "--write-scene " +
      scene.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(r.output,
            "error: gearsim design tune: --structure: a cascade scene takes cascade or "
            "cascade:Z1/P1,Z2/P2 (zeros and poles of C1 and C2, each 0..6), got "
            "'cascade:9/1,2/2'\n");
  EXPECT_FALSE(fs::exists(scene));
}

// --video end to end: the MP4 and the run's outputs appear; a bad size writes nothing at all.
TEST(CliTest, RunWritesAVideoOrNothing) {
  const gearsim::testing::ScratchDir scratch;
  const fs::path out = scratch / "video";
  const Result r = RunCli(
      "run scenes/servo_pid.yaml --set simulation.duration_s=0.2 --set reference.time_s=0.1 "
      "--set metrics.steady_state_window_s=0.1 --set 'metrics.specs={}' --size 160x120 "
      "--video " +
      (out / "v.mp4").string() + " --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_GT(fs::file_size(out / "v.mp4"), 1000u);
  EXPECT_TRUE(fs::exists(out / "metrics.json"));
  EXPECT_NE(r.output.find("frames     6 ("), std::string::npos) << r.output;  // 0.2 s x 30 fps
  const fs::path bad = scratch / "video_bad";
  const Result b = RunCli("run scenes/servo_pid.yaml --size 161x120 --video " +
                          (bad / "v.mp4").string() + " --out " + bad.string());
  EXPECT_EQ(b.exit_code, 2) << b.output;
  EXPECT_EQ(b.output, "error: --size 161x120: size: expected WIDTHxHEIGHT, even, e.g. 1280x720\n");
  EXPECT_FALSE(fs::exists(bad));
}

// The renderer is a module opened only by a run that draws: the dynamic loader's own account
// (LD_DEBUG=libs) of a run without pictures has none of OSMesa, LLVM and libav, and that of a run
// with a video has them.
TEST(CliTest, OnlyARunThatDrawsLoadsTheRenderer) {
  const gearsim::testing::ScratchDir scratch;
  const std::string run =
      "run scenes/servo_pid.yaml --set simulation.duration_s=0.1 "
      "--set reference.time_s=0.05 --set metrics.steady_state_window_s=0.05 "
      "--set 'metrics.specs={}' --quiet --out ";
  const Result plain = RunCli("--version > /dev/null; LD_DEBUG=libs " + std::string(GEARSIM_CLI) +
                              " " + run + (scratch / "plain").string());
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  ASSERT_NE(plain.output.find("libyaml-cpp"), std::string::npos) << plain.output;  // it reports
  for (const char* library : {"libOSMesa", "libLLVM", "libavcodec", "libgearsim_pictures"}) {
    EXPECT_EQ(plain.output.find(library), std::string::npos) << library;
  }
  const Result drawn = RunCli("--version > /dev/null; LD_DEBUG=libs " + std::string(GEARSIM_CLI) +
                              " " + run + (scratch / "drawn").string() +
                              " --size 160x120 --video " + (scratch / "drawn" / "v.mp4").string());
  ASSERT_EQ(drawn.exit_code, 0) << drawn.output;
  for (const char* library : {"libOSMesa", "libavcodec", "libgearsim_pictures"}) {
    EXPECT_NE(drawn.output.find(library), std::string::npos) << library;
  }
}

TEST(CliTest, HelpTeachesTheUsage) {
  const Result top = RunCli("--help");
  EXPECT_EQ(top.exit_code, 0);
  EXPECT_NE(top.output.find("run"), std::string::npos);
  const Result run = RunCli("run --help");
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_NE(run.output.find("--set"), std::string::npos);
  EXPECT_NE(run.output.find("--out"), std::string::npos);
}

}  // namespace
