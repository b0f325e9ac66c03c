#pragma once
// One scenario run end to end: simulate it and compute its metrics from the record.

#include <vector>

#include "models/maglev/maglev_ball.h"
#include "models/servo/play_probe.h"
#include "sim/run/metrics.h"
#include "sim/run/recorder.h"
#include "sim/scenario/scenario.h"

namespace gearsim::sim {

/// A teeth-law mesh: its play from the geometry and as the play probe found it in Bullet.
struct ToothMeshReport {
  models::Mesh mesh = models::Mesh::kMotorLoad;
  MeshGeometry geometry;
  models::PlayMeasurement measured;
};

struct RunResult {
  Recorder recorder;
  std::vector<ToothMeshReport> tooth_meshes;
  std::vector<models::PlantEvent> events;
  Metrics metrics;
  long physics_steps = 0;
};

class Simulator;

/// Simulates the scenario and computes its metrics. Throws SimulationError on divergence.
RunResult RunScenario(const ScenarioConfig& config);
/// The computed and measured play of every teeth-law mesh of a servo scene (none otherwise).
std::vector<ToothMeshReport> ReportToothMeshes(const ScenarioConfig& config);
/// The result of a finished simulation: its record, metrics and events.
RunResult ResultOf(const ScenarioConfig& config, const Simulator& simulator);

}  // namespace gearsim::sim
