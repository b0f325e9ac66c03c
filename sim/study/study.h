#pragma once
// `gearsim study backlash`: the play of a mesh swept for one or more servo controllers, each point
// run twice (as the scene is, and with a seeded load kick after it has settled, because a hunting
// cycle can coexist with a rest state), limit cycles measured in the late window and set next to
// the describing function's prediction. The report folder is written by WriteStudyReport.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace gearsim::sim {

struct StudyOptions {
  std::vector<std::string> scenes;  // one per controller
  std::vector<double> play_deg;     // the swept play, deg at the driven wheel
  std::string mesh = "motor_load";  // plant.meshes.<mesh>
  std::vector<std::string> overrides;
  double kick_deg_s = 20.0;  // the kick's size: uniform in [0.5, 1] of this, random sign
  std::uint64_t seed = 1;
  double window_s = 1.5;  // the late window: the last window_s of each run
  int jobs = 1;
  std::filesystem::path out;
  bool video_worst = false;
  std::string command_line;  // for the report
};

/// "start:stop:step" (inclusive, e.g. 0:2:0.1) as values start + i step; throws ConfigError.
std::vector<double> ParsePlayRange(const std::string& text);

/// One play value of one controller: the two runs and the prediction.
struct StudyRow {
  std::string controller;  // the scene's name
  std::string scene;
  double play_deg = 0.0;
  nlohmann::json nominal, perturbed;  // batch result files (status, metrics, extra)
  double kick_deg_s = 0.0;
  nlohmann::json prediction;  // BacklashDocument
};

struct StudyResult {
  std::vector<StudyRow> rows;  // controller by controller, play ascending
  std::optional<std::filesystem::path> worst_video;
  std::string worst_case;  // which point, and why it is the worst
};

/// Runs every point (resumable: DIR/runs/<controller>/ is a batch folder of each controller),
/// then writes the report (summary.csv, plots/, report.md) and with video_worst DIR/worst.mp4.
StudyResult RunBacklashStudy(const StudyOptions& options);

}  // namespace gearsim::sim
