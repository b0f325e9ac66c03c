#pragma once
// `gearsim analyze`: the linear model of a scene's plant and loop, and what it predicts.

#include <nlohmann/json.hpp>
#include <string>

#include "sim/scenario/scenario.h"

namespace gearsim::sim {

/// The analysis as a JSON document: plant (state space and transfer function), open-loop poles,
/// reachability and observability ranks per sensor, the loop with the scene's controller
/// (continuous), margins at every crossing, closed-loop poles, stable gain bands of a scalar loop
/// gain, the Nyquist count; for the maglev also whether velocity feedback can stabilize it and
/// the cascade's specs judged on the linear model.
nlohmann::json AnalyzeScenario(const ScenarioConfig& config);

/// A readable report of the same document.
std::string AnalysisReport(const nlohmann::json& analysis);

}  // namespace gearsim::sim
