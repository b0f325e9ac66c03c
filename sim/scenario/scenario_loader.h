#pragma once

#include <set>
#include <string>
#include <vector>

#include "sim/scenario/scenario.h"

namespace gearsim::sim {

/// Reads a scenario file, applies `overrides` ("dotted.key=value", each parsed as YAML), and
/// validates everything: unknown keys, missing keys, wrong types, units, ranges and physical
/// consistency. Throws ConfigError with "file:line:col: key: problem" (or "--set key=value: ...").
ScenarioConfig LoadScenario(const std::string& path,
                            const std::vector<std::string>& overrides = {});

/// The same from YAML text, `file` naming it in messages.
ScenarioConfig LoadScenarioText(const std::string& text, const std::string& file,
                                const std::vector<std::string>& overrides = {},
                                std::set<std::string>* queried_keys = nullptr);

/// A scenario a run recorded (RecordScenarioTree, as metrics.json holds it), loaded and checked
/// as a scene file is; messages name `label` and the key (the tree has no lines).
ScenarioConfig LoadRecordedScenario(const YAML::Node& recorded, const std::string& label);

}  // namespace gearsim::sim
