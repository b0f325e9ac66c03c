#pragma once
// A finished batch for a person: OUT/report.md and OUT/report.html (one offline page), with what
// was swept, the points per status, per swept key a plot of the step metrics against it
// (OUT/plots/, gnuplot PNG and SVG from summary.csv itself), and summary.csv as a table.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace gearsim::sim {

/// Writes the report of the batch in `out` (its summary.csv written, `manifest` its manifest):
/// deterministic as summary.csv is (no times, any job count). Returns what gnuplot could not
/// draw, empty when every plot was drawn (the report says so too).
std::string WriteBatchReport(const std::filesystem::path& out, const nlohmann::json& manifest);

}  // namespace gearsim::sim
