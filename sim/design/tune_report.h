#pragma once
// What `gearsim design tune` prints and writes: the report, the tuned scene, the trade-off.

#include <filesystem>
#include <string>

#include "sim/design/tuner.h"

namespace gearsim::sim {

/// The structure, each parameter with its meaning (the scene's -> tuned), each target's value
/// against its limit for the scene's controller and the tuned one, and when they are not all met,
/// the specs that bind (alone or in pairs) with the best each reaches.
std::string TuneReport(const ScenarioConfig& base, const TuneRequest& request,
                       const TuneOutcome& outcome);

/// The base scene with the tuned controller in place of its own (specs and all else kept), the
/// report as a comment on top.
std::string TunedScene(const ScenarioConfig& base, const TuneOutcome& outcome,
                       const std::string& report);

/// folder/trade_off.csv (one row per FrontPoint, the parameters in the last columns) and its
/// plot trade_off.png and .svg (one panel per relaxed spec: the binding spec's best value against
/// the relaxed limit, the binding limit as a line). Returns what kept gnuplot from drawing, empty
/// when drawn. @pre outcome.front is not empty.
std::string WriteTradeOff(const std::filesystem::path& folder, const TuneOutcome& outcome);

}  // namespace gearsim::sim
