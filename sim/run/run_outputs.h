#pragma once
// What a run leaves behind: DIR/timeseries.csv, DIR/metrics.json and a summary for a person.

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "sim/run/run_scenario.h"
#include "sim/scenario/scenario.h"

namespace gearsim::sim {

/// FNV-1a 64 of the recorded scenario (RecordScenarioTree: what runs, as metrics.json's
/// `scenario` writes it) and the gearsim version, as 16 hex digits: two texts that load to the
/// same configuration have the same hash.
std::string InputHash(const ScenarioConfig& config);

/// The recorded scenario (RecordScenarioTree) as JSON: metrics.json's `scenario`, numbers as
/// numbers.
nlohmann::json ScenarioJson(const ScenarioConfig& config);

/// The inverse of ScenarioJson: metrics.json's `scenario` as the tree RecordScenarioTree wrote
/// (an integral number as an integer, any other as its shortest exact decimal), to load back.
YAML::Node ScenarioTreeOf(const nlohmann::json& scenario);

/// metrics.json: every metric, pass/fail per spec, the resolved scenario, version and hash.
nlohmann::json MetricsJson(const ScenarioConfig& config, const RunResult& result);

/// Writes DIR/timeseries.csv and DIR/metrics.json, each to a temporary name first and renamed
/// into place, so a reader never sees half a file.
void WriteRunOutputs(const std::filesystem::path& dir, const ScenarioConfig& config,
                     const RunResult& result);

/// A few lines for a person: the metrics and PASS/FAIL per spec.
std::string Summary(const ScenarioConfig& config, const RunResult& result);
/// A compliant mesh's own mode against the physics step, as the summary and analyze say it:
/// its frequency, w_n dt and the damping the implicit contact adds (docs/model.md, "Tooth
/// compliance").
std::string MeshModeText(const models::MeshCompliance& compliance, double physics_step_s);

}  // namespace gearsim::sim
