#pragma once
// The scenario a run records: written from the loaded configuration, not from the text it was
// loaded from, so that it is what ran (every default filled in, every derived gain explicit),
// and it loads back into the same configuration, bit for bit.

#include <yaml-cpp/yaml.h>

#include <string>

#include "sim/scenario/scenario.h"

namespace gearsim::sim {

/// A complete scene file of `config`: every key the loader reads, in SI keys (`_rad`, `_m`),
/// numbers in their shortest form that reads back exactly; a transfer function as its
/// num/den polynomials, state feedback as its explicit gains and observer poles, the servo as
/// the scene gave it with its model error, the maglev's parameters with their offsets added in.
/// LoadScenarioText of it gives a configuration whose record is the same text.
std::string RecordScenario(const ScenarioConfig& config);

/// The tree RecordScenario writes out, for a reader that would otherwise parse that text again.
YAML::Node RecordScenarioTree(const ScenarioConfig& config);

}  // namespace gearsim::sim
