#pragma once
// Helpers for the sim tests: load a shipped scene with overrides, run it, compare series.

#include <string>
#include <vector>

#include "sim/run/run_outputs.h"
#include "sim/scenario/scenario_loader.h"

namespace gearsim::sim::testing {

inline std::string ScenePath(const std::string& name) {
  return std::string(GEARSIM_SOURCE_DIR) + "/scenes/" + name;
}

inline ScenarioConfig LoadScene(const std::string& name,
                                const std::vector<std::string>& sets = {}) {
  return LoadScenario(ScenePath(name), sets);
}

}  // namespace gearsim::sim::testing
