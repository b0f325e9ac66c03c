#pragma once
// What the exact one-period map (hunting_cycles.h) answers over many points, too many to run in
// Bullet: 2-D maps of the largest hunting cycle (the swept play or tolerance against a controller
// gain scale, or against the restitution), and the tolerance answer (the largest value of the swept
// quantity whose cycle stays below a bound, found by bisection on the prediction and confirmed by
// one Bullet run). docs/model.md, section 4b.

#include <optional>
#include <string>
#include <vector>

#include "sim/analysis/hunting_cycles.h"
#include "sim/scenario/scenario.h"

namespace gearsim::sim {

struct StudyOptions;
struct StudyRow;

/// The kicks of a map's cell: +- 0.1, 1, 10, 100, 1000 deg/s (one per decade of the study's scan).
std::vector<double> MapKicks_rad_s();

/// The largest attracting cycle's peak to peak (rad) that `search`'s kicks reach; 0 when every kick
/// ends at rest; nullopt when the scene has no exact map.
std::optional<double> LargestCyclePp_rad(const ScenarioConfig& config, const HuntingSearch& search);

/// The exact map's largest attracting cycle of a scene, and where.
struct RevolutionWorst {
  double pp_deg = 0.0;         // peak to peak; 0 when every kick ends at rest
  double set_point_deg = 0.0;  // the set point it is at
  double play_deg = 0.0;       // the motor-load mesh's play there
  /// Of the kicks that end on it, the nearest in size to the preferred one (the study's own): a
  /// kick at the edge of a basin (the smallest that starts the cycle) may end elsewhere in a run
  /// whose cycle differs from the map's by the physics step's error. 0 at rest.
  double kick_rad_s = 0.0;
};

/// The largest cycle at the scene's own set point over the default kick scan (hunting_cycles.h);
/// 0 where every kick rests or the scene has no exact map (no play).
RevolutionWorst LargestCycleAt(const ScenarioConfig& config, double preferred_kick_rad_s);

/// The scene with the step's final value moved to `set_point_rad` (a step or steps reference).
ScenarioConfig AtSetPoint(const ScenarioConfig& config, double set_point_rad);

/// The set points the worst over a revolution is taken at: the motor-load mesh's tightest and
/// loosest places (of kPlaySamplesPerRevolution) and kRevolutionPlaces equal steps of the load's
/// turn, each in (0, 360] deg so that the step keeps its sign; the scene's own set point alone
/// when the play does not change along the revolution.
inline constexpr int kRevolutionPlaces = 4;
std::vector<double> RevolutionSetPoints_rad(const ScenarioConfig& config);

/// The largest cycle over those set points (docs/model.md, section 4b: the map at another set
/// point differs only by the play there), on `jobs` threads.
RevolutionWorst WorstOverRevolution(const ScenarioConfig& config, double preferred_kick_rad_s,
                                    int jobs);

enum class MapAxis { kGainScale, kRestitution };

/// One controller's map: rows y (gain scales or restitutions), columns x (the swept values).
struct CycleMap {
  std::string controller;
  MapAxis axis = MapAxis::kGainScale;
  std::vector<double> x, y;
  std::vector<std::vector<std::optional<double>>> pp_deg;  // [iy][ix]; nullopt: no map there
  int cycles = 0, rests = 0, unavailable = 0;              // cells of each kind
};

/// The study's maps (options.map_gain_scales, options.map_restitutions), each controller's cells
/// computed on options.jobs threads from the points as the study ran them.
std::vector<CycleMap> ComputeCycleMaps(const StudyOptions& options,
                                       const std::vector<StudyRow>& rows);

/// One controller's answer to --max-cycle-deg.
struct ToleranceAnswer {
  std::string controller;
  double bound_deg = 0.0;  // the cycle's peak to peak must stay below this
  /// below: the largest value with every swept value up to it below the bound; nullopt when the
  /// first swept value is already above it. above_all: no swept value reaches the bound.
  std::optional<double> largest_value;
  bool above_all = false;
  double play_deg = 0.0;  // the play at largest_value (computed, for a tolerance; at the set point)
  /// Where the confirming run rests: the scene's set point, or for the wheels' errors the set
  /// point of the worst cycle along the revolution.
  double set_point_deg = 0.0;
  double predicted_pp_deg = 0.0;   // the map's largest cycle there
  double first_over_value = 0.0;   // the bracket's upper end (not above_all)
  double first_over_pp_deg = 0.0;  // the map's cycle there
  int bisections = 0;
  double bracket = 0.0;  // first_over_value - largest_value after the bisection (not above_all)
  /// The Bullet run at largest_value with a kick the map's largest cycle comes from (of those, the
  /// nearest in size to the study's kick).
  double confirm_kick_deg_s = 0.0;
  /// The wheels' errors: the play probe's play at that set point (Bullet's check of the computed
  /// play there) and the exact map's largest cycle at that play.
  double probed_play_deg = 0.0, probed_map_pp_deg = 0.0;
  std::string confirm_status;   // the run's status (ok, error: ...)
  double confirmed_pp_deg = 0;  // its late-window cycle's peak to peak (0: at rest)
  /// Two separate verdicts. The prediction is confirmed when the run agrees with it: both at
  /// rest, or peak to peak within kToleranceAgreement. The run's own cycle may still land on
  /// either side of the bound (the finite physics step moves Bullet's cycle by a fraction of a
  /// percent, and the answer is where the prediction meets the bound).
  bool prediction_confirmed = false;
  bool run_below_bound = false;
};

/// How near the confirming run's peak to peak must be to the prediction's (relative).
inline constexpr double kToleranceAgreement = 0.01;

/// For each controller: scans its rows (the study's values, in order) for the first whose
/// predicted cycle reaches options.max_cycle_deg, bisects between it and the value before it,
/// and runs the answer in Bullet.
std::vector<ToleranceAnswer> AnswerTolerance(const StudyOptions& options,
                                             const std::vector<StudyRow>& rows, double kick_time_s);

}  // namespace gearsim::sim
