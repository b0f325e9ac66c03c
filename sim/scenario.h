#pragma once
// A scenario after loading: plain structs, SI only, immutable once loaded.

#include <optional>
#include <string>
#include <vector>

#include "controllers/pid.h"
#include "models/servo_plant.h"

namespace gearsim::sim {

struct TimeConfig {
  double duration_s = 5.0;
  double physics_step_s = 1e-4;
  double control_period_s = 1e-3;  // an integer multiple of physics_step_s
  int substeps = 10;               // control_period_s / physics_step_s
};

/// Reference r(t) in rad of load angle.
struct Reference {
  enum class Kind { kStep, kSteps, kSine };
  struct Step {
    double time_s = 0.0;
    double value_rad = 0.0;
  };
  Kind kind = Kind::kStep;
  std::vector<Step> steps;     // kStep: one entry; kSteps: in time order, each holds until the next
  double amplitude_rad = 0.0;  // kSine
  double frequency_Hz = 0.0;   // kSine
  double offset_rad = 0.0;     // kSine
  double start_s = 0.0;        // kSine starts here (r = offset before)

  double At(double time_s) const;
  /// The time the metrics measure from and the size of the step they judge.
  double step_time_s() const;
  double step_size_rad() const;
};

struct ControllerConfig {
  enum class Kind { kPid };
  Kind kind = Kind::kPid;
  controllers::PidParams pid;
};

/// Pass/fail limits; an empty one is not judged.
struct Specs {
  std::optional<double> settling_time_s;
  std::optional<double> overshoot_pct;
  std::optional<double> steady_state_error_rad;
  std::optional<double> rise_time_s;
};

struct MetricsConfig {
  // The settling band: absolute (rad) or relative to the step size (percent). Exactly one is set.
  std::optional<double> settling_band_rad;
  std::optional<double> settling_band_pct;
  double steady_state_window_s = 0.5;  // the mean over the last window is the final value
  Specs specs;
};

struct ScenarioConfig {
  std::string name;
  std::string source_file;
  std::string resolved_yaml;  // the scenario tree after --set overrides, as YAML text
  models::ServoParams servo;
  TimeConfig time;
  Reference reference;
  ControllerConfig controller;
  MetricsConfig metrics;
};

}  // namespace gearsim::sim
