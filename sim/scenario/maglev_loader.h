#pragma once
// Reading a maglev scene's `plant:` section: the parameters with the per-student offsets, the
// driver, the gap sensor's noise and the initial state.

#include "models/maglev/maglev_ball.h"
#include "sim/scenario/controller_descriptor.h"
#include "sim/scenario/scenario.h"
#include "sim/scenario/yaml_reader.h"

namespace gearsim::sim {

models::MaglevParams ReadMaglev(YamlMap plant, const TimeConfig& time);

/// Reads the section into `config` and returns what the controller is read against: commands are
/// deviations from the operating point's voltage.
ControllerContext ReadMaglevSection(YamlMap& plant, const models::Disturbance& disturbance,
                                    ScenarioConfig& config);
/// The section as RecordScenario writes it: the parameters with their offsets added in.
YAML::Node RecordMaglevSection(const ScenarioConfig& config);

}  // namespace gearsim::sim
