#pragma once
// `gearsim study backlash`: the play of a mesh swept for one or more servo controllers, each point
// run twice (as the scene is, and with a seeded load kick after it has settled, because a hunting
// cycle can coexist with a rest state), limit cycles measured in the late window and set next to
// the describing function's prediction. The report folder is written by WriteStudyReport.

#include <array>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "models/gear_train.h"
#include "sim/analysis/backlash_prediction.h"
#include "sim/study/limit_cycle.h"

namespace gearsim::sim {

/// Half peak-to-peak below this (deg of load angle) is rest, not a limit cycle.
inline constexpr double kRestAmplitude_deg = 1e-4;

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

/// What the study measures in each finished run, besides its metrics (computed in the batch
/// worker, stored under "extra" in the point's result file). Load angles in deg.
struct StudyMeasurement {
  LimitCycle cycle;         // in the late window; amplitude and first harmonic in deg
  double late_impacts = 0;  // motor-load (or swept mesh) impacts in the late window
  /// The step response every 2 ms from 50 ms before the step to 600 ms after: (t - t_step in s,
  /// load angle in deg).
  std::vector<std::array<double, 2>> step_trace;
};

/// One run of the study as its batch result file records it.
struct StudyRun {
  std::string status;  // ok, spec_failed, diverged, error
  std::string reason;
  std::optional<double> settling_time_s, overshoot_pct, steady_state_error_deg, iae;
  std::optional<StudyMeasurement> measured;  // empty when the run did not finish

  bool hunts() const { return measured && measured->cycle.found; }
};

/// One play value of one controller: the two runs and the prediction.
struct StudyRow {
  std::string controller;  // the scene's name
  std::string scene;
  double play_deg = 0.0;
  models::MeshSpec mesh;  // the swept mesh as it ran (law, restitution, stiffness)
  StudyRun nominal, perturbed;
  double kick_deg_s = 0.0;
  BacklashPrediction prediction;
};

/// The batch result file's JSON and back, the edge of the typed study rows.
nlohmann::json ToJson(const StudyMeasurement& measurement);
StudyRun StudyRunFromResult(const nlohmann::json& result_file);

struct StudyResult {
  std::vector<StudyRow> rows;  // controller by controller, play ascending
  std::optional<std::filesystem::path> worst_video;
  std::string worst_case;  // which point, and why it is the worst
};

/// Runs every point (resumable: DIR/runs/<controller>/ is a batch folder of each controller),
/// then writes the report (summary.csv, plots/, report.md) and with video_worst DIR/worst.mp4.
StudyResult RunBacklashStudy(const StudyOptions& options);

}  // namespace gearsim::sim
