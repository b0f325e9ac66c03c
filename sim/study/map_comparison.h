#pragma once
// The backlash study's exact-map columns and sections: the hunting cycle the exact one-period map
// predicts for each point (hunting_cycles.h) next to the simulated one, and the kick scan (which
// load kicks from rest end at rest, which on a cycle).

#include <map>
#include <string>
#include <vector>

#include "sim/study/study.h"

namespace gearsim::sim {

/// The simulated cycle (the kicked run's, else the run's as the scene is) against the cycle the
/// map's run from the same kick ends on.
struct MapComparison {
  bool simulated = false;
  const HuntingCycle* predicted = nullptr;  // none: the map ends at rest (or has no map)
  double sim_period_s = 0.0, sim_pp_deg = 0.0;
  double period_error = 0.0, pp_error = 0.0;  // (map - sim) / sim, when both have a cycle
};
MapComparison CompareWithMap(const StudyRow& row);

/// summary.csv's columns for the map, after the simulated ones.
inline constexpr const char* kMapCsvHeader =
    "predicted_cycle,predicted_period_s,predicted_period_control_steps,predicted_pp_deg,"
    "predicted_first_harmonic_deg,predicted_stable,predicted_period_error,predicted_pp_error";
std::string MapCsvColumns(const StudyRow& row);  // starting with a comma

/// report.md: one controller's table of the map against the simulation, and its kick scan.
std::string MapSection(const std::string& name, const std::vector<const StudyRow*>& rows);

/// plots/: the kick scan of every controller at its largest swept value, as .dat and .gp.
void AddKickScanPlots(const std::vector<std::string>& names,
                      const std::map<std::string, std::vector<const StudyRow*>>& rows,
                      std::map<std::string, std::string>& files);

}  // namespace gearsim::sim
