#include "sim/run/run_scenario.h"

#include <cmath>
#include <string>

#include "sim/run/simulator.h"
#include "sim/scenario/controller_descriptor.h"
#include "sim/scenario/plant_descriptor.h"

namespace gearsim::sim {
namespace {

// The attenuation of an injected sinusoid (input voltage or sensor noise) at the true output:
// the load angle for the servo, the ball's gap for the maglev.
void MeasureTones(const ScenarioConfig& config, RunResult& result) {
  const PlantDescriptor& plant = DescriptorOf(config);
  const models::Disturbance& d = plant.InputDisturbance(config);
  const auto output = result.recorder.Column(plant.true_output_signal());
  const auto& t = result.recorder.times();
  const double window = config.metrics.late_window_s;
  Metrics& m = result.metrics;
  if (d.kind == models::Disturbance::Kind::kSine && d.volts != 0.0) {
    m.disturbance_output_amplitude = ToneAmplitude(t, output, d.frequency_Hz, window);
    if (m.disturbance_output_amplitude) {
      m.disturbance_attenuation = *m.disturbance_output_amplitude / std::abs(d.volts);
    }
  }
  if (const std::optional<SensorTone> noise = plant.SensorToneOf(config)) {
    m.noise_output_amplitude = ToneAmplitude(t, output, noise->frequency_Hz, window);
    if (m.noise_output_amplitude)
      m.noise_attenuation = *m.noise_output_amplitude / noise->amplitude;
  }
}

}  // namespace

RunResult RunScenario(const ScenarioConfig& config) {
  Simulator simulator(config);
  simulator.Run();
  RunResult result = ResultOf(config, simulator);
  result.tooth_meshes = ReportToothMeshes(config);
  return result;
}

std::vector<ToothMeshReport> ReportToothMeshes(const ScenarioConfig& config) {
  std::vector<ToothMeshReport> reports;
  const models::GearTrainParams* gears = DescriptorOf(config).GearTrain(config);
  if (!gears) return reports;
  const models::GearTrainParams& train = *gears;
  for (models::Mesh mesh : {models::Mesh::kMotorLoad, models::Mesh::kLoadSensor}) {
    if (train.mesh(mesh).law != models::ContactLaw::kTeeth) continue;
    reports.push_back({mesh, models::MeshGeometryOf(train, mesh),
                       models::MeasurePlay(train, mesh, config.time.physics_step_s)});
  }
  return reports;
}

RunResult ResultOf(const ScenarioConfig& config, const Simulator& simulator) {
  RunResult result;
  result.recorder = simulator.recorder();
  result.physics_steps = simulator.physics_steps();
  result.events.assign(simulator.events().begin(), simulator.events().end());
  const Recorder& rec = result.recorder;
  const LoopUnits units = UnitsOf(config.plant);
  const auto time = rec.times();
  const auto output = rec.Column(std::string("y_") + units.si);
  const auto command = rec.Column("controller.u_V");
  const auto current = rec.Column(DescriptorOf(config).current_signal());
  StepResponse response;
  response.time_s = time;
  response.output = output;
  response.command_V = command;
  response.current_A = current;
  response.step_time_s = config.reference.step_time_s();
  response.final_reference = config.reference.At(response.step_time_s);
  response.initial = response.final_reference - config.reference.step_size();
  const CommandRange limits = DescriptorOf(config.controller).Limits(config.controller);
  response.command_min = limits.min;
  response.command_max = limits.max;
  response.sensor_quantum = DescriptorOf(config).SensorQuantum(config);
  result.metrics = ComputeMetrics(response, config.metrics);
  MeasureTones(config, result);
  JudgeMetrics(result.metrics, config.metrics.specs, units);
  return result;
}
}  // namespace gearsim::sim
