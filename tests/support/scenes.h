#pragma once
// Scene helpers for the tests: the path of a shipped scene, and a scene loaded with overrides.

#include <string>
#include <vector>

#include "sim/scenario/scenario_loader.h"

namespace gearsim::testing {

inline std::string ScenePath(const std::string& name) {
  return std::string(GEARSIM_SOURCE_DIR) + "/scenes/" + name;
}

inline sim::ScenarioConfig LoadScene(const std::string& name,
                                     const std::vector<std::string>& sets = {}) {
  return sim::LoadScenario(ScenePath(name), sets);
}

}  // namespace gearsim::testing
