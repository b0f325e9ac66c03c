#pragma once
// One scenario run end to end: simulate, compute metrics, write the outputs.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "models/maglev_ball.h"
#include "sim/metrics.h"
#include "sim/recorder.h"
#include "sim/scenario.h"

namespace gearsim::sim {

struct RunResult {
  Recorder recorder;
  std::vector<models::MaglevEvent> events;
  Metrics metrics;
  long physics_steps = 0;
};

class Simulator;

/// Simulates the scenario and computes its metrics. Throws SimulationError on divergence.
RunResult RunScenario(const ScenarioConfig& config);
/// The result of a finished simulation: its record, metrics and events.
RunResult ResultOf(const ScenarioConfig& config, const Simulator& simulator);

/// FNV-1a 64 of `text` as 16 hex digits.
std::string HashText(const std::string& text);
/// FNV-1a 64 of the resolved scenario text and the gearsim version, as 16 hex digits.
std::string InputHash(const ScenarioConfig& config);

/// metrics.json: every metric, pass/fail per spec, the resolved scenario, version and hash.
nlohmann::json MetricsJson(const ScenarioConfig& config, const RunResult& result);

/// Writes DIR/timeseries.csv and DIR/metrics.json, each to a temporary name first and renamed
/// into place, so a reader never sees half a file.
void WriteRunOutputs(const std::filesystem::path& dir, const ScenarioConfig& config,
                     const RunResult& result);

/// A few lines for a person: the metrics and PASS/FAIL per spec.
std::string Summary(const ScenarioConfig& config, const RunResult& result);

/// Writes `content` to `path` through a temporary name, so a reader never sees half a file.
void WriteFileAtomically(const std::filesystem::path& path, const std::string& content);

const char* Version();
/// How this binary was built: build type, compiler, flags, sanitizers (for batch manifests).
nlohmann::json BuildInfo();

}  // namespace gearsim::sim
