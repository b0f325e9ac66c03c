#pragma once
// One scenario run end to end: simulate it and compute its metrics from the record.

#include <optional>
#include <vector>

#include "models/maglev/maglev_ball.h"
#include "models/servo/play_probe.h"
#include "models/servo/tooth_compliance.h"
#include "sim/run/metrics.h"
#include "sim/run/recorder.h"
#include "sim/scenario/scenario.h"

namespace gearsim::sim {

/// A teeth-law mesh: its play from the geometry and as the play probe found it in Bullet.
/// The play of a mesh whose wheels have errors, along the driven wheel's revolution: its least and
/// largest, and where (the driven wheel's physical angle).
struct PlayRange {
  double min_rad = 0.0, max_rad = 0.0, min_at_rad = 0.0, max_at_rad = 0.0;
};

struct ToothMeshReport {
  models::Mesh mesh = models::Mesh::kMotorLoad;
  MeshGeometry geometry;
  models::PlayMeasurement measured;  // where the train starts
  /// With manufacturing errors: the geometry's play along the revolution (runout), and the play
  /// probe's at kRangeProbes equal steps of it and at the geometry's tightest and loosest places.
  std::vector<PlayAtAngle> along;
  std::optional<PlayRange> computed_range, measured_range;
  std::optional<models::MeshCompliance> compliance;  // compliant teeth
};
inline constexpr int kRangeProbes = 8;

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
