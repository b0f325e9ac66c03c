#pragma once
// `gearsim study backlash`: the play of a mesh swept for one or more servo controllers (directly,
// or through a tolerance of the teeth law: the centre-distance error or a wheel's thinning), each
// point run twice (as the scene is, and with a seeded load kick after it has settled, because a
// hunting cycle can coexist with a rest state), limit cycles measured in the late window and set
// next to the describing function's prediction. The report folder is written by WriteStudyReport.

#include <array>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "models/servo/gear_train.h"
#include "sim/analysis/backlash_prediction.h"
#include "sim/analysis/hunting_cycles.h"
#include "sim/batch/batch.h"
#include "sim/run/limit_cycle.h"
#include "sim/study/cycle_maps.h"

namespace gearsim::sim {

struct RunResult;

/// What the study sweeps: the play itself, a tolerance the teeth law turns into play (the
/// centre-distance error, a thinning), what a designer chooses of the wheels as made (their
/// runout, their ISO 1328 accuracy grade), or the set point's place on the revolution.
enum class StudyQuantity { kPlay, kCentreDistanceError, kThinning, kRunout, kGrade, kSetPoint };

/// The wheels' errors (runout, grade): their play changes along the revolution, and the study
/// answers for every set point.
inline bool SweepsWheelErrors(StudyQuantity q) {
  return q == StudyQuantity::kRunout || q == StudyQuantity::kGrade;
}

/// The swept quantity as the scenario, the tables and the plots name it.
struct SweptKey {
  /// The scenario keys each point sets to the value, e.g. plant.meshes.motor_load.backlash_deg;
  /// one per wheel for a wheel's error.
  std::vector<std::string> keys;
  std::string column;  // summary.csv's column, e.g. centre_distance_error_mm
  std::string label;   // the axis label, e.g. "centre-distance error (mm)"
  std::string unit;    // deg or mm; empty for the grade

  std::string keys_text(const char* quote = "") const;  // "a, b" (quoted: "`a`, `b`")
  /// "0.02 mm", "7" (the grade has no unit).
  std::string With(double value) const;
};

struct StudyOptions;
/// The keys of the study's quantity. Thinning is that of the mesh's outer wheel: the motor gear
/// for motor_load, the sensor gear for load_sensor (the load gear is in both meshes); runout and
/// grade those of options.wheels; the set point is the step's reference.amplitude_deg.
SweptKey SweptKeyOf(const StudyOptions& options);

/// Every default of a study, for `gearsim study backlash` and the library alike.
struct StudyOptions {
  std::vector<std::string> scenes;  // one per controller
  StudyQuantity quantity = StudyQuantity::kPlay;
  std::vector<double> values;       // the swept values, in the quantity's unit (deg or mm)
  std::string mesh = "motor_load";  // plant.meshes.<mesh>
  /// The wheels whose runout or grade is swept (motor, load, sensor); empty: both wheels of mesh.
  std::vector<std::string> wheels;
  std::vector<std::string> overrides;
  double kick_deg_s = 20.0;  // the kick's size: uniform in [0.5, 1] of this, random sign
  std::uint64_t seed = 1;
  double window_s = 1.5;  // the late window: the last window_s of each run
  int jobs = DefaultJobs();
  std::filesystem::path out = "out/backlash_study";
  bool video_worst = false;
  std::string command_line;  // for the report
  /// 2-D maps of the predicted cycle (cycle_maps.h): the swept values against these gain scales
  /// (--map-gain-scale) and restitutions (--map-restitution); empty: no map.
  std::vector<double> map_gain_scales, map_restitutions;
  /// --max-cycle-deg: the largest swept value whose predicted cycle stays below this.
  std::optional<double> max_cycle_deg;
  /// Progress over every run of the study, as a batch gives it (batch.h).
  std::function<void(const Progress&)> progress;
};

/// "start:stop:step" (inclusive, e.g. 0:2:0.1) as values start + i step; throws ConfigError naming
/// `flag` (e.g. --play-deg). Negative values only where `signed_values` (a centre-distance error).
std::vector<double> ParseSweepRange(const std::string& text, const std::string& flag,
                                    bool signed_values);

/// What the study measures in each finished run, besides its metrics (computed in the batch
/// worker, stored under "extra" in the point's result file). Load angles in deg.
struct StudyMeasurement {
  LimitCycle cycle;         // in the late window; peak to peak and first harmonic in deg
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

/// One swept value of one controller: the two runs and the prediction.
struct StudyRow {
  std::string controller;  // the scene's name
  std::string scene;
  double value = 0.0;     // the swept value, in its unit
  double play_deg = 0.0;  // the mesh's play as it ran (computed from the teeth, at the set point)
  double set_point_deg = 0.0;  // the step's final value (load angle)
  /// Wheels with errors: the play's least and largest along the revolution (else play_deg).
  double play_min_deg = 0.0, play_max_deg = 0.0;
  /// A sweep of the wheels' errors: the exact map's largest cycle at every set point of the
  /// revolution (cycle_maps.h, WorstOverRevolution); empty otherwise.
  std::optional<RevolutionWorst> worst;
  std::vector<std::string> overrides;  // the point as it ran, without the kick
  models::MeshSpec mesh;               // the swept mesh as it ran (law, restitution, stiffness)
  StudyRun nominal, perturbed;
  double kick_deg_s = 0.0;
  BacklashPrediction prediction;
  /// The exact map's kick scan from rest; its first kick is the study's own (kick_deg_s).
  HuntingPrediction hunting;

  /// The run the predictions are judged against: the kicked one if it hunts, else the other.
  const StudyRun& judged() const { return perturbed.hunts() ? perturbed : nominal; }
};

/// What the study measures in a finished run (`mesh`'s impacts), the late window its last window_s.
StudyMeasurement MeasureStudyRun(const ScenarioConfig& config, const RunResult& result,
                                 double window_s, const std::string& mesh);
/// What a point sets for `value`: the swept keys (and, for a grade, the runout and the single
/// pitch deviation it gives each wheel, so that no explicit key of the scene outranks it), as
/// "key=value" overrides of `base`.
std::vector<std::string> ValueOverrides(const StudyOptions& options, const ScenarioConfig& base,
                                        double value);
/// The swept keys alone set to `value` (all ValueOverrides gives but for a grade).
std::vector<std::string> SweptOverrides(const StudyOptions& options, double value);
/// A row's overrides with the swept value replaced by `value`.
std::vector<std::string> OverridesAtValue(const StudyOptions& options, const StudyRow& row,
                                          double value);

/// The batch result file's JSON and back, the edge of the typed study rows.
nlohmann::json ToJson(const StudyMeasurement& measurement);
StudyRun StudyRunFromResult(const nlohmann::json& result_file);

struct StudyResult {
  std::vector<StudyRow> rows;  // controller by controller, in the order of the values
  std::optional<std::filesystem::path> worst_video;
  std::string worst_case;                   // which point, and why it is the worst
  std::vector<CycleMap> maps;               // options.map_gain_scales, map_restitutions
  std::vector<ToleranceAnswer> tolerances;  // options.max_cycle_deg
};

/// The study's exit code: the worst of its runs' (sim/core/exit_codes.h).
int ExitCodeOf(const StudyResult& result);

/// Runs every point (resumable: DIR/runs/<controller>/ is a batch folder of each controller),
/// then writes the report (summary.csv, plots/, report.md) and with video_worst DIR/worst.mp4.
StudyResult RunBacklashStudy(const StudyOptions& options);

}  // namespace gearsim::sim
