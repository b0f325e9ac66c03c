#pragma once
// Reading the scene's sections other than the plant and the controller: `simulation`,
// `reference`, `disturbance`, `metrics` and `render`'s camera.

#include "models/disturbance.h"
#include "sim/core/snapshot.h"
#include "sim/scenario/scenario.h"
#include "sim/scenario/yaml_reader.h"

namespace gearsim::sim {

TimeConfig ReadTime(YamlMap map, PlantKind plant);
MetricsConfig ReadMetrics(YamlMap map, PlantKind plant, const TimeConfig& time);
/// The reference changes while the run lasts, leaving the metrics' steady-state window after
/// its last change: a step after the end would "settle" at once and pass every spec.
Reference ReadReference(YamlMap map, PlantKind plant, const TimeConfig& time,
                        double steady_state_window_s);
models::Disturbance ReadDisturbance(YamlMap map, double default_start_s, const TimeConfig& time);
/// The `render:` section's camera (its `gl` key is read by the caller).
Camera ReadCamera(YamlMap& map);

}  // namespace gearsim::sim
