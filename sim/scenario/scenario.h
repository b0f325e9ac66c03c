#pragma once
// A scenario after loading: plain structs, SI only, immutable once loaded.

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "controllers/lti_controller.h"
#include "controllers/pid.h"
#include "controllers/pole_placement.h"
#include "controllers/state_feedback.h"
#include "sim/core/errors.h"
#include "sim/core/pictures.h"
#include "sim/core/snapshot.h"
#include "sim/scenario/plant_config.h"

namespace YAML {
class Node;
}

namespace gearsim::sim {

/// The longest run, in simulated seconds (about 116 days).
inline constexpr double kMaxDuration_s = 1e7;
/// A run lasts at least this many control periods (the metrics need a response to measure).
inline constexpr long kMinControlPeriods = 10;
/// The time series keeps one row per control period, all in memory until written.
inline constexpr long kMaxControlSteps = 10'000'000;
/// simulation.max_physics_steps may be raised up to this.
inline constexpr double kPhysicsStepsCeiling = 1e11;

struct TimeConfig {
  double duration_s = 5.0;  // an integer multiple of control_period_s
  double physics_step_s = 1e-4;
  double control_period_s = 1e-3;  // an integer multiple of physics_step_s
  int substeps = 10;               // control_period_s / physics_step_s
  /// A run refuses to start beyond this many physics steps (a typo in a duration or a step would
  /// otherwise run for days); a scene raises it on purpose.
  double max_physics_steps = 1e8;
  /// simulation.step_scheme (docs/model.md, section 7a); the loader's default is kLeapfrog for
  /// the servo, and the maglev has only kSymplecticEuler.
  models::StepScheme step_scheme = models::StepScheme::kSymplecticEuler;
  /// simulation.rigid_ratios (docs/model.md, section 7b); the servo only.
  bool merge_rigid_ratios = true;
};

/// The loop's output quantity: SI inside (rad of load angle for the servo, m of gap deviation
/// from h_eq for the maglev), an edge unit in scenario keys, CSV columns and reports.
struct LoopUnits {
  const char* si;      // "rad", "m"
  const char* edge;    // "deg", "mm"
  double edge_per_si;  // 180/pi, 1000
};
LoopUnits UnitsOf(PlantKind plant);
inline LoopUnits UnitsOf(const PlantConfig& plant) { return UnitsOf(KindOf(plant)); }

/// A `steps` reference has at most this many steps.
inline constexpr std::size_t kMaxReferenceSteps = 10000;

/// Reference r(t) in the loop's SI unit (see LoopUnits).
struct Reference {
  enum class Kind { kStep, kSteps, kSine };
  struct Step {
    double time_s = 0.0;
    double value = 0.0;
  };
  Kind kind = Kind::kStep;
  std::vector<Step> steps;    // kStep: one entry; kSteps: in time order, each holds until the next
  double amplitude = 0.0;     // kSine
  double frequency_Hz = 0.0;  // kSine
  double offset = 0.0;        // kSine
  double start_s = 0.0;       // kSine starts here (r = offset before)

  double At(double time_s) const;
  /// The time the metrics measure from and the size of the step they judge.
  double step_time_s() const;
  double step_size() const;
};

/// How a state-feedback controller's gains came about, for reports.
struct StateFeedbackOrigin {
  std::optional<controllers::StateFeedbackDesign> design;  // from the scene's specs; else explicit
  double observer_speedup = 0.0;  // observer poles = this times the slowest closed-loop poles
};

struct ControllerConfig {
  enum class Kind { kPid, kTransferFunction, kCascade, kStateFeedback };
  Kind kind = Kind::kPid;
  controllers::PidParams pid;
  controllers::TransferFunction transfer_function;  // kTransferFunction
  controllers::TransferFunction inner, outer;       // kCascade: v = inner(outer(r - y) - y)
  controllers::DiscretizationSpec discretization;
  controllers::CommandLimits limits;                // transfer-function kinds
  controllers::StateFeedbackParams state_feedback;  // kStateFeedback (limits inside)
  StateFeedbackOrigin state_feedback_origin;
};

/// Pass/fail limits; an empty one is not judged.
struct Specs {
  std::optional<double> settling_time_s;
  std::optional<double> overshoot_pct;
  std::optional<double> steady_state_error;
  std::optional<double> rise_time_s;
  std::optional<double> disturbance_attenuation;  // output amplitude (SI) per disturbance volt
  std::optional<double> noise_attenuation;        // true output amplitude per noise amplitude
  /// The bands the attenuation specs hold over where a model can scan them (`analyze`, `design
  /// tune`): every input sine below disturbance_below_Hz, every sensor sine from noise_above_Hz
  /// to the control rate's Nyquist frequency. A run judges at the tone it injects.
  std::optional<double> disturbance_below_Hz;
  std::optional<double> noise_above_Hz;
  /// The servo's hunting: the load angle's peak to peak on the largest hunting cycle, deg; a run
  /// judges its late window (MetricsConfig::hunting_window_s), `analyze` and `design tune` the
  /// exact map's largest attracting cycle (docs/model.md section 5).
  std::optional<double> hunting_pp_deg;
};

struct MetricsConfig {
  // The settling band: absolute (loop SI unit) or relative to the step size (percent).
  std::optional<double> settling_band;
  std::optional<double> settling_band_pct;
  double steady_state_window_s = 0.5;  // the mean over the last window is the final value
  double late_window_s = 0.05;         // tones are measured over whole periods in this window
  /// A loop quantity's resolution, relative to the step (or, with no step, to the settling band):
  /// an overshoot or steady-state error below it (or below the sensor's quantum) is reported as 0
  /// (docs/model.md section 5).
  double resolution_of_step = 1e-9;
  bool record_raw_values = false;  // metrics.json also keeps the values before that rounding
  /// The hunting spec's late window, s; empty: HuntingWindow_s's default.
  std::optional<double> hunting_window_s;
  Specs specs;
};

/// The last stretch of a run over which a run judges the hunting spec: metrics.hunting_window_s,
/// else min(1.5 s, half the time after the step) (1.5 s: the backlash study's late window).
double HuntingWindow_s(const MetricsConfig& metrics, double duration_s, double step_time_s);
/// When the backlash study (and `design tune --verify`) kicks the load: after the step has
/// settled, before the late window, window_start - min(0.5 s, half the time from the step to it).
double KickBeforeWindow_s(double window_start_s, double step_time_s);

struct ScenarioConfig {
  std::string name;
  std::string source_file;
  /// What the scene may run but not accurately, each "file:line:col: key: why" (an elastic mesh
  /// too stiff for its physics step to resolve); `run` prints them on stderr.
  std::vector<std::string> warnings;
  // The scene's tree after extends and --set, as the loader read it (shared by copies of the
  // configuration: YAML::Clone it to change it). Kept as a tree: writing it out as text took a
  // tenth of a short run's start-up, and only `design` reads it.
  std::shared_ptr<const YAML::Node> resolved_tree;
  PlantConfig plant;  // the plant's alternative (plant_config.h), read by its descriptor
  TimeConfig time;
  Reference reference;
  ControllerConfig controller;
  MetricsConfig metrics;
  Camera camera;                      // `render:` section: the view of --video and --frames
  GlBackend gl = GlBackend::kOsMesa;  // render.gl: the off-screen OpenGL back end

  /// The plant's alternative; asking a scene for another plant's is a bug (InternalError).
  /// servo(): as simulated (with the model error); servo_nominal(): as the scene gives it.
  ServoConfig& servo_config() { return Alternative<ServoConfig>(); }
  const ServoConfig& servo_config() const { return Alternative<ServoConfig>(); }
  models::ServoParams& servo() { return servo_config().simulated; }
  const models::ServoParams& servo() const { return servo_config().simulated; }
  models::ServoParams& servo_nominal() { return servo_config().nominal; }
  const models::ServoParams& servo_nominal() const { return servo_config().nominal; }
  double& servo_a_scale() { return servo_config().a_scale; }
  double servo_a_scale() const { return servo_config().a_scale; }
  models::MaglevParams& maglev() { return Alternative<models::MaglevParams>(); }
  const models::MaglevParams& maglev() const { return Alternative<models::MaglevParams>(); }

 private:
  template <class T>
  T& Alternative() {
    GEARSIM_DEMAND(std::holds_alternative<T>(plant));
    return std::get<T>(plant);
  }
  template <class T>
  const T& Alternative() const {
    GEARSIM_DEMAND(std::holds_alternative<T>(plant));
    return std::get<T>(plant);
  }
};

}  // namespace gearsim::sim
