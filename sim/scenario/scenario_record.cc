#include "sim/scenario/scenario_record.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <vector>

#include "sim/scenario/controller_descriptor.h"
#include "sim/scenario/record_values.h"

namespace gearsim::sim {
namespace {

using record::List;
using record::Number;

YAML::Node Mesh(const models::MeshSpec& mesh) {
  YAML::Node m;
  const bool teeth = mesh.law == models::ContactLaw::kTeeth;
  // A teeth mesh's play follows from its wheels' thinning and its centre distance error.
  if (!teeth) m["backlash_rad"] = Number(mesh.backlash_rad);
  m["law"] = teeth ? "teeth" : mesh.law == models::ContactLaw::kElastic ? "elastic" : "dead_zone";
  if (teeth) m["centre_distance_error_m"] = Number(mesh.centre_distance_error_m);
  m["restitution"] = Number(mesh.restitution);
  m["stiffness_Nm_per_rad"] = Number(mesh.stiffness_Nm_per_rad);
  m["damping_Nm_s_per_rad"] = Number(mesh.damping_Nm_s_per_rad);
  return m;
}

YAML::Node Gear(const models::GearSpec& gear) {
  YAML::Node g;
  g["teeth"] = gear.teeth;
  g["module_m"] = Number(gear.module_m);
  g["face_width_m"] = Number(gear.face_width_m);
  g["pressure_angle_rad"] = Number(gear.pressure_angle_rad);
  g["addendum_coefficient"] = Number(gear.addendum_coefficient);
  g["dedendum_coefficient"] = Number(gear.dedendum_coefficient);
  g["profile_shift"] = Number(gear.profile_shift);
  g["thinning_m"] = Number(gear.thinning_m);
  g["mass_kg"] = Number(gear.mass_kg);
  if (gear.inertia_kg_m2) g["inertia_kg_m2"] = Number(*gear.inertia_kg_m2);
  return g;
}

YAML::Node ServoSection(const models::ServoParams& s, double a_scale) {
  YAML::Node p;
  p["type"] = "servo";
  p["motor"]["resistance_ohm"] = Number(s.motor.resistance_ohm);
  p["motor"]["inductance_H"] = Number(s.motor.inductance_H);
  p["motor"]["torque_constant_Nm_per_A"] = Number(s.motor.torque_constant_Nm_per_A);
  p["motor"]["rotor_inertia_kg_m2"] = Number(s.train.rotor_inertia_kg_m2);
  p["motor"]["friction_Nm_s_per_rad"] = Number(s.train.rotor_friction_Nm_s_per_rad);
  YAML::Node gearhead = Mesh(s.train.gearhead);
  gearhead["ratio"] = Number(s.train.gearhead_ratio);
  p["gearhead"] = gearhead;
  p["gears"]["motor"] = Gear(s.train.motor_gear);
  p["gears"]["load"] = Gear(s.train.load_gear);
  p["gears"]["sensor"] = Gear(s.train.sensor_gear);
  p["inertia_mode"] =
      s.train.inertia_mode == models::InertiaMode::kPerWheel ? "per_wheel" : "reflected_total";
  p["load_inertia_kg_m2"] = Number(s.train.load_axis_inertia_kg_m2);
  p["load_friction_Nm_s_per_rad"] = Number(s.train.load_friction_Nm_s_per_rad);
  p["solver_iterations"] = s.train.solver_iterations;
  p["meshes"]["motor_load"] = Mesh(s.train.motor_load);
  p["meshes"]["load_sensor"] = Mesh(s.train.load_sensor);
  if (s.train.has_tooth_contact()) {
    const models::ToothContactSettings& t = s.train.tooth_contact;
    p["tooth_contact"]["world_scale"] = Number(t.world_scale);
    p["tooth_contact"]["margin_m"] = Number(t.margin_m);
    p["tooth_contact"]["erp"] = Number(t.erp);
    p["tooth_contact"]["contact_band_m"] = Number(t.contact_band_m);
    p["tooth_contact"]["solver_iterations"] = t.solver_iterations;
  }
  p["sensor"]["gain_V_per_rad"] = Number(s.sensor.gain_V_per_rad);
  p["sensor"]["adc_bits"] = s.sensor.adc_bits;
  p["sensor"]["adc_range_V"] = Number(s.sensor.adc_range_V);
  p["sensor"]["noise_std_V"] = Number(s.sensor.noise_std_V);
  p["sensor"]["seed"] = s.sensor.seed;
  p["amplifier"]["limit_V"] = Number(s.amplifier_limit_V);
  p["load_kick"]["time_s"] = Number(s.load_kick.time_s);
  p["load_kick"]["speed_rad_s"] = Number(s.load_kick.speed_rad_s);
  p["model_error"]["a_scale"] = Number(a_scale);
  return p;
}

YAML::Node MaglevSection(const models::MaglevParams& m) {
  YAML::Node p;
  p["type"] = "maglev";
  p["mass_kg"] = Number(m.mass_kg);
  // The per-student offsets are in these sums already (alpha_H, beta_ohm, gamma_... = 0).
  p["inductance_H"] = Number(m.inductance_H);
  p["resistance_ohm"] = Number(m.resistance_ohm);
  p["force_constant_N_m2_per_A2"] = Number(m.force_constant_N_m2_per_A2);
  p["damping_N_s_per_m"] = Number(m.damping_N_s_per_m);
  p["gravity_m_s2"] = Number(m.gravity_m_s2);
  p["nominal_voltage_V"] = Number(m.nominal_voltage_V);
  p["ball_radius_m"] = Number(m.ball_radius_m);
  p["floor_gap_m"] = Number(m.floor_gap_m);
  p["min_gap_m"] = Number(m.min_gap_m);
  p["restitution"] = Number(m.restitution);
  p["amplifier"]["min_V"] = Number(m.amplifier_min_V);
  p["amplifier"]["max_V"] = Number(m.amplifier_max_V);
  using Kind = models::PositionNoiseParams::Kind;
  const Kind noise = m.sensor_noise.kind;
  p["sensor"]["noise"] = noise == Kind::kWhite         ? "white"
                         : noise == Kind::kBandLimited ? "band_limited"
                         : noise == Kind::kSine        ? "sine"
                                                       : "none";
  p["sensor"]["level_m"] = Number(m.sensor_noise.level_m);
  p["sensor"]["frequency_Hz"] = Number(m.sensor_noise.frequency_Hz);
  p["sensor"]["cutoff_Hz"] = Number(m.sensor_noise.cutoff_Hz);
  p["sensor"]["seed"] = m.sensor_noise.seed;
  // initial_gap_m 0 and initial_current_A < 0 mean the operating point: no key.
  if (m.initial_gap_m != 0.0) p["initial"]["gap_m"] = Number(m.initial_gap_m);
  p["initial"]["speed_m_s"] = Number(m.initial_speed_m_s);
  if (m.initial_current_A >= 0.0) p["initial"]["current_A"] = Number(m.initial_current_A);
  return p;
}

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
  YAML::Node specs(YAML::NodeType::Map);
  auto put = [&](const std::string& key, const std::optional<double>& value) {
    if (value) specs[key] = Number(*value);
  };
  put("settling_time_s", m.specs.settling_time_s);
  put("overshoot_pct", m.specs.overshoot_pct);
  put("rise_time_s", m.specs.rise_time_s);
  put("disturbance_attenuation", m.specs.disturbance_attenuation);
  put("noise_attenuation", m.specs.noise_attenuation);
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
  const bool servo = config.plant == PlantKind::kServo;
  YAML::Node root;
  root["name"] = config.name;
  root["plant"] = servo ? ServoSection(config.servo_nominal, config.servo_a_scale)
                        : MaglevSection(config.maglev);
  root["simulation"]["duration_s"] = Number(config.time.duration_s);
  root["simulation"]["physics_step_s"] = Number(config.time.physics_step_s);
  root["simulation"]["control_period_s"] = Number(config.time.control_period_s);
  root["simulation"]["max_physics_steps"] = Number(config.time.max_physics_steps);
  root["simulation"]["step_scheme"] =
      config.time.step_scheme == models::StepScheme::kLeapfrog ? "leapfrog" : "symplectic_euler";
  if (servo) {
    root["simulation"]["rigid_ratios"] = config.servo.train.merge_rigid_ratios ? "merged" : "rows";
  }
  root["reference"] = ReferenceSection(config.reference, si);
  root["disturbance"] =
      DisturbanceSection(servo ? config.servo.disturbance : config.maglev.disturbance);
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
