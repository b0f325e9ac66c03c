#pragma once
// One scenario run end to end: simulate it and compute its metrics from the record.

#include <vector>

#include "models/maglev_ball.h"
#include "sim/run/metrics.h"
#include "sim/run/recorder.h"
#include "sim/scenario/scenario.h"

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

}  // namespace gearsim::sim
