#pragma once

#include <memory>

#include "controllers/controller.h"
#include "models/servo_plant.h"
#include "sim/recorder.h"
#include "sim/scenario.h"

namespace gearsim::sim {

/// The plant, controller and recorder of one run, built from a scenario. Owns its Bullet world.
class Simulator {
 public:
  explicit Simulator(const ScenarioConfig& config);

  /// Runs the whole scenario. Every control step: sample the sensor, form the loop's output
  /// (sensor volts / K_T = load angle in rad), update the controller, hold its command over
  /// `substeps` physics steps (plant ODEs, one Bullet step, read back), record one row.
  /// Throws SimulationError when the state stops being finite.
  void Run();

  const Recorder& recorder() const { return recorder_; }
  models::ServoPlant& plant() { return *plant_; }
  long physics_steps() const { return physics_steps_; }

 private:
  void RecordRow(double time_s, double reference_rad, double output_rad);

  const ScenarioConfig config_;  // a copy: the simulator may outlive the caller's config
  std::unique_ptr<models::ServoPlant> plant_;
  std::unique_ptr<controllers::Controller> controller_;
  Recorder recorder_;
  double command_V_ = 0.0;
  long physics_steps_ = 0;
};

}  // namespace gearsim::sim
