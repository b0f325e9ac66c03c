#include "sim/simulator.h"

#include <cmath>

#include "controllers/pid.h"
#include "sim/core/errors.h"
#include "sim/core/units.h"

namespace gearsim::sim {

Simulator::Simulator(const ScenarioConfig& config)
    : config_(config),
      plant_(std::make_unique<models::ServoPlant>(config.servo)),
      controller_(std::make_unique<controllers::Pid>(config.controller.pid)) {}

void Simulator::Run() {
  const TimeConfig& time = config_.time;
  // Integer step counts: t = k * dt never drifts, and the last step lands on duration_s.
  const long control_steps = std::lround(time.duration_s / time.control_period_s);
  const double sensor_gain = config_.servo.sensor.gain_V_per_rad;
  double sensor_V = 0.0;
  for (long k = 0; k <= control_steps; ++k) {
    const double t = static_cast<double>(k) * time.control_period_s;
    plant_->Measure({&sensor_V, 1});
    const double output_rad = sensor_V / sensor_gain;
    const double reference_rad = config_.reference.At(t);
    controller_->Update(t, time.control_period_s, {&reference_rad, 1}, {&output_rad, 1},
                        {&command_V_, 1});
    plant_->ApplyCommand({&command_V_, 1});
    RecordRow(t, reference_rad, output_rad);
    if (k == control_steps) break;
    for (int s = 0; s < time.substeps; ++s) {
      const double t_physics = static_cast<double>(physics_steps_) * time.physics_step_s;
      plant_->PreStep(t_physics, time.physics_step_s);
      plant_->StepPhysics(time.physics_step_s);
      ++physics_steps_;
      plant_->PostStep(static_cast<double>(physics_steps_) * time.physics_step_s);
    }
  }
}

void Simulator::RecordRow(double time_s, double reference_rad, double output_rad) {
  recorder_.BeginRow(time_s);
  recorder_.Add("r_rad", reference_rad);
  recorder_.Add("y_rad", output_rad);
  recorder_.Add("r_deg", RadToDeg(reference_rad));
  recorder_.Add("y_deg", RadToDeg(output_rad));
  controller_->Record(recorder_);
  plant_->Record(recorder_);
}

}  // namespace gearsim::sim
