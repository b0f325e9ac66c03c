#include "sim/run/run_scenario.h"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "sim/core/units.h"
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

// The hunting spec's window (docs/model.md section 5): the load angle's late stretch, a cycle there
// told apart from rest (half its peak to peak at least 1e-4 deg) and from a transient.
void MeasureHunting(const ScenarioConfig& config, RunResult& result) {
  if (!config.metrics.specs.hunting_pp_deg) return;
  const double window =
      HuntingWindow_s(config.metrics, config.time.duration_s, config.reference.step_time_s());
  result.metrics.hunting =
      DetectLimitCycle(result.recorder.times(), result.recorder.Column("y_deg"),
                       config.time.duration_s - window, kRestAmplitude_deg);
}

// The least and largest of `plays` (play, angle) pairs.
PlayRange RangeOf(const std::vector<std::pair<double, double>>& plays) {
  PlayRange r{plays.front().first, plays.front().first, plays.front().second, plays.front().second};
  for (const auto& [play, at] : plays) {
    if (play < r.min_rad) r = {play, r.max_rad, at, r.max_at_rad};
    if (play > r.max_rad) r = {r.min_rad, play, r.min_at_rad, at};
  }
  return r;
}

// The computed range, and the probe's at kRangeProbes equal steps of the revolution and at the
// computed tightest and loosest places (Bullet's check of the geometry).
void MeasureAlongRevolution(const models::GearTrainParams& train, double dt_s,
                            ToothMeshReport& report) {
  std::vector<std::pair<double, double>> computed;
  for (const PlayAtAngle& p : report.along) computed.emplace_back(p.play_rad, p.driven_angle_rad);
  report.computed_range = RangeOf(computed);
  std::vector<double> places = {report.computed_range->min_at_rad,
                                report.computed_range->max_at_rad};
  for (int i = 0; i < kRangeProbes; ++i) places.push_back(2.0 * kPi * i / kRangeProbes);
  // The probe takes the driven wheel's body angle: physical = sense x body.
  const double sense = models::PhysicalSense()[static_cast<int>(report.mesh) + 1];
  std::vector<std::pair<double, double>> measured;
  for (double at : places) {
    measured.emplace_back(models::MeasurePlay(train, report.mesh, dt_s, sense * at).play_rad(), at);
  }
  report.measured_range = RangeOf(measured);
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
    ToothMeshReport report;
    report.mesh = mesh;
    report.geometry = models::MeshGeometryOf(train, mesh);
    report.measured = models::MeasurePlay(train, mesh, config.time.physics_step_s);
    report.along = models::PlayAlongRevolutionOf(train, mesh);
    if (!report.along.empty()) MeasureAlongRevolution(train, config.time.physics_step_s, report);
    report.compliance = models::ComplianceOf(train, mesh);
    reports.push_back(std::move(report));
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
  MeasureHunting(config, result);
  JudgeMetrics(result.metrics, config.metrics.specs, units);
  return result;
}
}  // namespace gearsim::sim
