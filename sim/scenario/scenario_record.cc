#include "sim/scenario/scenario_record.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <vector>

#include "sim/scenario/controller_descriptor.h"
#include "sim/scenario/plant_descriptor.h"
#include "sim/scenario/record_values.h"

namespace gearsim::sim {
namespace {

using record::List;
using record::Number;

YAML::Node ReferenceSection(const sim::Reference& r, const std::string& si) {
  YAML::Node n;
  switch (r.kind) {
    case Reference::Kind::kStep:
      n["type"] = "step";
      n["time_s"] = Number(r.steps.front().time_s);
      n["amplitude_" + si] = Number(r.steps.front().value);
      break;
    case Reference::Kind::kSteps:
      n["type"] = "steps";
      for (const Reference::Step& step : r.steps) {
        YAML::Node item;
        item["time_s"] = Number(step.time_s);
        item["value_" + si] = Number(step.value);
        item.SetStyle(YAML::EmitterStyle::Flow);
        n["steps"].push_back(item);
      }
      break;
    case Reference::Kind::kSine:
      n["type"] = "sine";
      n["amplitude_" + si] = Number(r.amplitude);
      n["offset_" + si] = Number(r.offset);
      n["frequency_Hz"] = Number(r.frequency_Hz);
      n["time_s"] = Number(r.start_s);
      break;
  }
  return n;
}

YAML::Node DisturbanceSection(const models::Disturbance& d) {
  YAML::Node n;
  using Kind = models::Disturbance::Kind;
  n["type"] = d.kind == Kind::kConstant ? "constant" : d.kind == Kind::kSine ? "sine" : "none";
  n["volts"] = Number(d.volts);
  n["start_s"] = Number(d.start_s);
  n["frequency_Hz"] = Number(d.frequency_Hz);
  return n;
}

YAML::Node MetricsSection(const MetricsConfig& m, const std::string& si) {
  YAML::Node n;
  if (m.settling_band) {
    n["settling_band_" + si] = Number(*m.settling_band);
  } else {
    n["settling_band_pct"] = Number(m.settling_band_pct.value_or(1.0));
  }
  n["steady_state_window_s"] = Number(m.steady_state_window_s);
  n["late_window_s"] = Number(m.late_window_s);
  n["resolution_of_step"] = Number(m.resolution_of_step);
  n["raw_values"] = m.record_raw_values ? "record" : "omit";
  // Recorded when given: a record without the key is the default, as before it existed.
  if (m.hunting_window_s) n["hunting_window_s"] = Number(*m.hunting_window_s);
  YAML::Node specs(YAML::NodeType::Map);
  auto put = [&](const std::string& key, const std::optional<double>& value) {
    if (value) specs[key] = Number(*value);
  };
  put("settling_time_s", m.specs.settling_time_s);
  put("overshoot_pct", m.specs.overshoot_pct);
  put("rise_time_s", m.specs.rise_time_s);
  put("disturbance_attenuation", m.specs.disturbance_attenuation);
  put("noise_attenuation", m.specs.noise_attenuation);
  put("hunting_pp_deg", m.specs.hunting_pp_deg);
  put("steady_state_error_" + si, m.specs.steady_state_error);
  n["specs"] = specs;
  return n;
}

YAML::Node RenderSection(const Camera& c, GlBackend gl) {
  YAML::Node n;
  n["gl"] = kGlBackendNames[static_cast<int>(gl)];
  n["camera"] = c.preset == CameraPreset::kFront ? "front"
                : c.preset == CameraPreset::kTop ? "top"
                                                 : "iso";
  if (c.eye) n["eye_m"] = List({c.eye->begin(), c.eye->end()});
  if (c.target) n["target_m"] = List({c.target->begin(), c.target->end()});
  n["field_of_view_deg"] = Number(c.field_of_view_deg);
  return n;
}

}  // namespace

YAML::Node RecordScenarioTree(const ScenarioConfig& config) {
  const std::string si = UnitsOf(config.plant).si;
  const PlantDescriptor& plant = DescriptorOf(config);
  YAML::Node root;
  root["name"] = config.name;
  root["plant"] = plant.RecordSection(config);
  root["simulation"]["duration_s"] = Number(config.time.duration_s);
  root["simulation"]["physics_step_s"] = Number(config.time.physics_step_s);
  root["simulation"]["control_period_s"] = Number(config.time.control_period_s);
  root["simulation"]["max_physics_steps"] = Number(config.time.max_physics_steps);
  root["simulation"]["step_scheme"] =
      config.time.step_scheme == models::StepScheme::kLeapfrog ? "leapfrog" : "symplectic_euler";
  YAML::Node simulation = root["simulation"];
  plant.RecordSimulation(config, simulation);
  root["reference"] = ReferenceSection(config.reference, si);
  root["disturbance"] = DisturbanceSection(plant.InputDisturbance(config));
  root["controller"] = DescriptorOf(config.controller).Record(config.controller);
  root["metrics"] = MetricsSection(config.metrics, si);
  root["render"] = RenderSection(config.camera, config.gl);
  return root;
}

std::string RecordScenario(const ScenarioConfig& config) {
  YAML::Emitter out;
  out << RecordScenarioTree(config);
  return std::string(out.c_str()) + "\n";
}

}  // namespace gearsim::sim
