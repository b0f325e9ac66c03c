#include "sim/scenario/scenario_loader.h"

#include <fmt/format.h>

#include <cmath>
#include <complex>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "models/servo_linear_model.h"
#include "sim/core/errors.h"
#include "sim/core/files.h"
#include "sim/core/text.h"
#include "sim/core/units.h"
#include "sim/scenario/controller_loader.h"
#include "sim/scenario/loop_model.h"
#include "sim/scenario/yaml_document.h"
#include "sim/scenario/yaml_reader.h"

namespace gearsim::sim {
namespace {

using models::ContactLaw;
using models::GearSpec;
using models::MeshSpec;

void ApplyOverride(YAML::Node& root, const std::string& text, YamlSource& source) {
  RequireText(text, "--set");
  const auto equals = text.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw ConfigError("--set " + text, text,
                      "expected key=value, e.g. plant.meshes.motor_load.backlash_deg=1");
  }
  const std::string path = text.substr(0, equals);
  const YamlOrigin origin{"--set " + text, false};
  const YAML::Node value = ParseYamlDocument(text.substr(equals + 1), origin, path);
  // Walk with fresh handles: assigning to a yaml-cpp node handle would rebind, not set.
  std::vector<std::string> keys;
  std::stringstream stream(path);
  for (std::string key; std::getline(stream, key, '.');) {
    if (key.empty()) {
      throw ConfigError(origin.label, path, "a key path must not have an empty part ('a..b')");
    }
    keys.push_back(key);
  }
  if (path.back() == '.') {
    throw ConfigError(origin.label, path, "a key path must not end with '.'");
  }
  std::vector<YAML::Node> chain = {root};
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    YAML::Node next = chain.back()[keys[i]];
    if (next && !next.IsMap() && !next.IsNull()) {
      throw ConfigError("--set " + text, path, fmt::format("'{}' is not a mapping", keys[i]));
    }
    chain.push_back(next);
  }
  chain.back()[keys.back()] = value;
  source.Attribute(path, origin);
}

MeshSpec ReadMesh(YamlMap map) {
  MeshSpec mesh;
  mesh.backlash_rad = map.Angle("backlash").value_or(0.0);
  map.Require(mesh.backlash_rad >= 0.0, map.Has("backlash_deg") ? "backlash_deg" : "backlash_rad",
              ">= 0", map.Has("backlash_deg") ? RadToDeg(mesh.backlash_rad) : mesh.backlash_rad);
  const std::string law = map.Choice("law", {"dead_zone", "elastic"}, "dead_zone");
  mesh.law = law == "elastic" ? ContactLaw::kElastic : ContactLaw::kDeadZone;
  mesh.restitution = map.Number("restitution", 0.0);
  map.Require(mesh.restitution >= 0.0 && mesh.restitution <= 1.0, "restitution", "in [0, 1]",
              mesh.restitution);
  const bool elastic = mesh.law == ContactLaw::kElastic;
  mesh.stiffness_Nm_per_rad =
      map.Number("stiffness_Nm_per_rad", elastic ? std::nullopt : std::optional(0.0));
  mesh.damping_Nm_s_per_rad = map.Number("damping_Nm_s_per_rad", 0.0);
  if (elastic) {
    map.Require(mesh.stiffness_Nm_per_rad > 0.0, "stiffness_Nm_per_rad", "> 0",
                mesh.stiffness_Nm_per_rad);
  }
  map.Require(mesh.damping_Nm_s_per_rad >= 0.0, "damping_Nm_s_per_rad", ">= 0",
              mesh.damping_Nm_s_per_rad);
  map.Finish();
  return mesh;
}

GearSpec ReadGear(YamlMap map) {
  GearSpec gear;
  gear.teeth = map.Integer("teeth", gear.teeth);
  map.Require(gear.teeth >= 6, "teeth", "an integer >= 6", gear.teeth);
  gear.module_m = map.Length("module").value_or(gear.module_m);
  map.Require(gear.module_m > 0.0, map.Has("module_mm") ? "module_mm" : "module_m", "> 0",
              gear.module_m);
  gear.face_width_m = map.Length("face_width").value_or(gear.face_width_m);
  map.Require(gear.face_width_m > 0.0, map.Has("face_width_mm") ? "face_width_mm" : "face_width_m",
              "> 0", gear.face_width_m);
  gear.mass_kg = map.Number("mass_kg", gear.mass_kg);
  map.Require(gear.mass_kg > 0.0, "mass_kg", "> 0", gear.mass_kg);
  if (map.Has("inertia_kg_m2")) {
    gear.inertia_kg_m2 = map.Number("inertia_kg_m2", std::nullopt);
    map.Require(*gear.inertia_kg_m2 > 0.0, "inertia_kg_m2", "> 0", *gear.inertia_kg_m2);
  } else {
    map.Number("inertia_kg_m2", 0.0);  // known key
  }
  map.Finish();
  return gear;
}

// The loop's output quantity in a key: an angle for the servo, a length for the maglev.
std::optional<double> LoopQuantity(YamlMap& map, const std::string& base, PlantKind plant) {
  return plant == PlantKind::kServo ? map.Angle(base) : map.Length(base);
}

std::string LoopKey(const std::string& base, PlantKind plant) {
  return base + "_" + UnitsOf(plant).edge;
}

// A missing loop quantity, with a hint when it was given in the other plant's unit.
[[noreturn]] void MissingLoopQuantity(const YamlMap& map, const std::string& base, PlantKind plant,
                                      const std::string& what) {
  const bool servo = plant == PlantKind::kServo;
  const LoopUnits u = UnitsOf(plant);
  std::string problem = fmt::format("missing; expected {} in {} ({}_{} or {}_{})", what, u.edge,
                                    base, u.edge, base, u.si);
  for (const char* other :
       servo ? std::vector<const char*>{"_mm", "_m"} : std::vector<const char*>{"_deg", "_rad"}) {
    if (map.Has(base + other)) {
      problem += fmt::format("; {}{} is {}, for the {}", base, other,
                             servo ? "a length" : "an angle", servo ? "maglev" : "servo");
      break;
    }
  }
  map.Fail(LoopKey(base, plant), problem);
}

// The servo as the scene describes it, and the model error to apply to the simulated one.
struct ServoReading {
  models::ServoParams nominal;
  double a_scale = 1.0;
};

// Model error a = s a_nom (a = A[1][1] = -(b_eq + (N k)^2 / R) / J_eq) with B unchanged: extra
// viscous friction (s - 1) |a_nom| J_eq on the load axis.
models::ServoParams WithModelError(const models::ServoParams& nominal, double a_scale) {
  const models::ServoLinearModel m = models::LinearizeServo(nominal);
  models::ServoParams actual = nominal;
  actual.train.load_friction_Nm_s_per_rad += (a_scale - 1.0) * -m.a_per_s * m.j_eq_kg_m2;
  return actual;
}

ServoReading ReadServo(YamlMap plant, double physics_step_s) {
  ServoReading reading;
  models::ServoParams& servo = reading.nominal;

  YamlMap motor = plant.Map("motor");
  servo.motor.resistance_ohm = motor.Number("resistance_ohm", servo.motor.resistance_ohm);
  motor.Require(servo.motor.resistance_ohm > 0.0, "resistance_ohm", "> 0",
                servo.motor.resistance_ohm);
  servo.motor.inductance_H = motor.Number("inductance_H", servo.motor.inductance_H);
  motor.Require(servo.motor.inductance_H >= 0.0, "inductance_H", ">= 0", servo.motor.inductance_H);
  servo.motor.torque_constant_Nm_per_A =
      motor.Number("torque_constant_Nm_per_A", servo.motor.torque_constant_Nm_per_A);
  motor.Require(servo.motor.torque_constant_Nm_per_A > 0.0, "torque_constant_Nm_per_A", "> 0",
                servo.motor.torque_constant_Nm_per_A);
  models::GearTrainParams& train = servo.train;
  train.rotor_inertia_kg_m2 = motor.Number("rotor_inertia_kg_m2", train.rotor_inertia_kg_m2);
  motor.Require(train.rotor_inertia_kg_m2 > 0.0, "rotor_inertia_kg_m2", "> 0",
                train.rotor_inertia_kg_m2);
  train.rotor_friction_Nm_s_per_rad =
      motor.Number("friction_Nm_s_per_rad", train.rotor_friction_Nm_s_per_rad);
  motor.Require(train.rotor_friction_Nm_s_per_rad >= 0.0, "friction_Nm_s_per_rad", ">= 0",
                train.rotor_friction_Nm_s_per_rad);
  motor.Finish();

  YamlMap gearhead = plant.Map("gearhead");
  train.gearhead_ratio = gearhead.Number("ratio", train.gearhead_ratio);
  gearhead.Require(train.gearhead_ratio > 0.0, "ratio", "> 0", train.gearhead_ratio);
  train.gearhead = ReadMesh(gearhead);  // the same keys as a mesh, plus ratio

  YamlMap gears = plant.Map("gears");
  train.motor_gear = ReadGear(gears.Map("motor"));
  train.load_gear = ReadGear(gears.Map("load"));
  train.sensor_gear = ReadGear(gears.Map("sensor"));
  gears.Finish();

  const std::string mode =
      plant.Choice("inertia_mode", {"reflected_total", "per_wheel"}, "reflected_total");
  train.inertia_mode =
      mode == "per_wheel" ? models::InertiaMode::kPerWheel : models::InertiaMode::kReflectedTotal;
  train.load_axis_inertia_kg_m2 = plant.Number("load_inertia_kg_m2", train.load_axis_inertia_kg_m2);
  plant.Require(train.load_axis_inertia_kg_m2 > 0.0, "load_inertia_kg_m2", "> 0",
                train.load_axis_inertia_kg_m2);
  train.load_friction_Nm_s_per_rad =
      plant.Number("load_friction_Nm_s_per_rad", train.load_friction_Nm_s_per_rad);
  plant.Require(train.load_friction_Nm_s_per_rad >= 0.0, "load_friction_Nm_s_per_rad", ">= 0",
                train.load_friction_Nm_s_per_rad);
  train.solver_iterations = plant.Integer("solver_iterations", train.solver_iterations);

  YamlMap meshes = plant.Map("meshes");
  train.motor_load = ReadMesh(meshes.Map("motor_load"));
  train.load_sensor = ReadMesh(meshes.Map("load_sensor"));
  meshes.Finish();

  YamlMap sensor = plant.Map("sensor");
  servo.sensor.gain_V_per_rad = sensor.Number("gain_V_per_rad", servo.sensor.gain_V_per_rad);
  servo.sensor.adc_bits = sensor.Integer("adc_bits", servo.sensor.adc_bits);
  servo.sensor.adc_range_V = sensor.Number("adc_range_V", servo.sensor.adc_range_V);
  servo.sensor.noise_std_V = sensor.Number("noise_std_V", servo.sensor.noise_std_V);
  servo.sensor.seed =
      static_cast<std::uint64_t>(sensor.Integer("seed", static_cast<int>(servo.sensor.seed)));
  ValidateAt(sensor, [&] { servo.sensor.Validate(); });
  sensor.Finish();

  YamlMap amplifier = plant.Map("amplifier");
  servo.amplifier_limit_V = amplifier.Number("limit_V", servo.amplifier_limit_V);
  amplifier.Require(servo.amplifier_limit_V > 0.0, "limit_V", "> 0", servo.amplifier_limit_V);
  amplifier.Finish();

  ValidateAt(plant, [&] { train.Validate(physics_step_s); });
  YamlMap kick = plant.Map("load_kick");
  servo.load_kick.time_s = kick.Number("time_s", 0.0);
  kick.Require(servo.load_kick.time_s >= 0.0, "time_s", ">= 0", servo.load_kick.time_s);
  servo.load_kick.speed_rad_s = DegToRad(kick.Number("speed_deg_s", 0.0));
  kick.Finish();
  YamlMap error = plant.Map("model_error");
  reading.a_scale = error.Number("a_scale", 1.0);
  // The friction the error adds must not be negative: s >= (N k)^2 / R / (b_eq + (N k)^2 / R).
  const models::ServoLinearModel m = models::LinearizeServo(servo);
  const double electrical = std::pow(m.total_ratio * servo.motor.torque_constant_Nm_per_A, 2) /
                            servo.motor.resistance_ohm;
  const double lowest = electrical / (m.b_eq_Nm_s_per_rad + electrical);
  error.Require(reading.a_scale >= lowest && reading.a_scale <= 100.0, "a_scale",
                fmt::format("in [{:.6g}, 100] (below, the friction it stands for would be "
                            "negative)",
                            lowest),
                reading.a_scale);
  error.Finish();
  plant.Finish();
  return reading;
}

models::MaglevParams ReadMaglev(YamlMap plant) {
  models::MaglevParams p;
  // the values of docs/model.md plus the per-student offsets alpha, beta, gamma.
  p.mass_kg = plant.Number("mass_kg", p.mass_kg);
  p.inductance_H = plant.Number("inductance_H", p.inductance_H) + plant.Number("alpha_H", 0.0);
  p.resistance_ohm =
      plant.Number("resistance_ohm", p.resistance_ohm) + plant.Number("beta_ohm", 0.0);
  p.force_constant_N_m2_per_A2 =
      plant.Number("force_constant_N_m2_per_A2", p.force_constant_N_m2_per_A2) +
      plant.Number("gamma_N_m2_per_A2", 0.0);
  p.damping_N_s_per_m = plant.Number("damping_N_s_per_m", p.damping_N_s_per_m);
  p.gravity_m_s2 = plant.Number("gravity_m_s2", p.gravity_m_s2);
  p.nominal_voltage_V = plant.Number("nominal_voltage_V", p.nominal_voltage_V);
  p.ball_radius_m = plant.Length("ball_radius").value_or(p.ball_radius_m);
  p.floor_gap_m = plant.Length("floor_gap").value_or(p.floor_gap_m);
  p.min_gap_m = plant.Length("min_gap").value_or(p.min_gap_m);
  p.restitution = plant.Number("restitution", p.restitution);
  YamlMap amplifier = plant.Map("amplifier");
  p.amplifier_min_V = amplifier.Number("min_V", p.amplifier_min_V);
  p.amplifier_max_V = amplifier.Number("max_V", p.amplifier_max_V);
  amplifier.Finish();
  YamlMap sensor = plant.Map("sensor");
  const std::string noise =
      sensor.Choice("noise", {"none", "white", "band_limited", "sine"}, "none");
  using NoiseKind = models::PositionNoiseParams::Kind;
  p.sensor_noise.kind = noise == "white"          ? NoiseKind::kWhite
                        : noise == "band_limited" ? NoiseKind::kBandLimited
                        : noise == "sine"         ? NoiseKind::kSine
                                                  : NoiseKind::kNone;
  p.sensor_noise.level_m = sensor.Length("level").value_or(0.0);
  sensor.Require(p.sensor_noise.level_m >= 0.0, sensor.Has("level_mm") ? "level_mm" : "level_m",
                 ">= 0", p.sensor_noise.level_m);
  p.sensor_noise.frequency_Hz = sensor.Number("frequency_Hz", 0.0);
  p.sensor_noise.cutoff_Hz = sensor.Number("cutoff_Hz", 0.0);
  if (p.sensor_noise.kind == NoiseKind::kSine) {
    sensor.Require(p.sensor_noise.frequency_Hz > 0.0, "frequency_Hz", "> 0 for sine noise",
                   p.sensor_noise.frequency_Hz);
  }
  if (p.sensor_noise.kind == NoiseKind::kBandLimited) {
    sensor.Require(p.sensor_noise.cutoff_Hz > 0.0, "cutoff_Hz", "> 0 for band-limited noise",
                   p.sensor_noise.cutoff_Hz);
  }
  p.sensor_noise.seed =
      static_cast<std::uint64_t>(sensor.Integer("seed", static_cast<int>(p.sensor_noise.seed)));
  sensor.Finish();
  YamlMap initial = plant.Map("initial");
  const auto offset = initial.Length("offset");
  const auto gap = initial.Length("gap");
  if (offset && gap)
    initial.Fail("gap_mm", "give either offset_mm (from h_eq) or gap_mm, not both");
  p.initial_speed_m_s = initial.Number("speed_m_s", 0.0);
  if (initial.Has("current_A")) {
    p.initial_current_A = initial.Number("current_A", std::nullopt);
    initial.Require(p.initial_current_A >= 0.0, "current_A", ">= 0", p.initial_current_A);
  } else {
    initial.Number("current_A", 0.0);  // known key
  }
  // Validate the parameters first: h_eq needs them.
  ValidateAt(plant, [&] {
    models::MaglevParams copy = p;
    copy.initial_gap_m = 0.0;
    copy.Validate();
  });
  const double h_eq = models::OperatingPoint(p).gap_m;
  if (gap || offset) {
    p.initial_gap_m = gap ? *gap : h_eq + *offset;
    const double room = p.floor_gap_m - 2.0 * p.ball_radius_m;
    if (!(p.initial_gap_m > 0.0 && p.initial_gap_m < room)) {
      initial.Fail(gap ? (initial.Has("gap_mm") ? "gap_mm" : "gap_m")
                       : (initial.Has("offset_mm") ? "offset_mm" : "offset_m"),
                   fmt::format("the ball must start between the magnet face and the floor, 0 < h "
                               "< {:.4g} mm; got h = {:.4g} mm (h_eq = {:.4g} mm)",
                               MToMm(room), MToMm(p.initial_gap_m), MToMm(h_eq)));
    }
  }
  initial.Finish();
  plant.Finish();
  return p;
}

TimeConfig ReadTime(YamlMap map) {
  TimeConfig time;
  time.duration_s = map.Number("duration_s", time.duration_s);
  map.Require(time.duration_s > 0.0, "duration_s", "> 0", time.duration_s);
  time.physics_step_s = map.Number("physics_step_s", time.physics_step_s);
  map.Require(time.physics_step_s > 0.0 && time.physics_step_s <= 1e-2, "physics_step_s",
              "in (0, 0.01]", time.physics_step_s);
  time.control_period_s = map.Number("control_period_s", time.control_period_s);
  const double ratio = time.control_period_s / time.physics_step_s;
  time.substeps = static_cast<int>(std::lround(ratio));
  if (time.substeps < 1 || std::abs(ratio - time.substeps) > 1e-9 * ratio) {
    map.Fail("control_period_s",
             fmt::format("must be an integer multiple of physics_step_s = {:g}, got {:g}",
                         time.physics_step_s, time.control_period_s));
  }
  map.Finish();
  return time;
}

Reference ReadReference(YamlMap map, PlantKind plant) {
  Reference r;
  const std::string unit = UnitsOf(plant).edge;
  const std::string kind = map.Choice("type", {"step", "steps", "sine"}, std::nullopt);
  if (kind == "step") {
    r.kind = Reference::Kind::kStep;
    const double time_s = map.Number("time_s", 1.0);
    map.Require(time_s >= 0.0, "time_s", ">= 0", time_s);
    const auto amplitude = LoopQuantity(map, "amplitude", plant);
    if (!amplitude) MissingLoopQuantity(map, "amplitude", plant, "the step size");
    r.steps = {{time_s, *amplitude}};
  } else if (kind == "steps") {
    r.kind = Reference::Kind::kSteps;
    for (YamlMap& item : map.MapList("steps")) {
      Reference::Step step;
      step.time_s = item.Number("time_s", std::nullopt);
      const auto value = LoopQuantity(item, "value", plant);
      if (!value) MissingLoopQuantity(item, "value", plant, "the reference level");
      step.value = *value;
      if (!r.steps.empty() && !(step.time_s > r.steps.back().time_s)) {
        item.Fail("time_s", fmt::format("must be later than the previous step's {:g} s, got {:g}",
                                        r.steps.back().time_s, step.time_s));
      }
      item.Finish();
      r.steps.push_back(step);
    }
    if (r.steps.empty())
      map.Fail("steps", "missing; expected a list of {time_s, value_" + unit + "}");
  } else {
    r.kind = Reference::Kind::kSine;
    r.amplitude = LoopQuantity(map, "amplitude", plant).value_or(0.0);
    r.offset = LoopQuantity(map, "offset", plant).value_or(0.0);
    r.frequency_Hz = map.Number("frequency_Hz", std::nullopt);
    map.Require(r.frequency_Hz > 0.0, "frequency_Hz", "> 0", r.frequency_Hz);
    r.start_s = map.Number("time_s", 1.0);
  }
  map.Finish();
  return r;
}

models::Disturbance ReadDisturbance(YamlMap map, double default_start_s) {
  models::Disturbance d;
  const std::string kind = map.Choice("type", {"none", "constant", "sine"}, "none");
  d.kind = kind == "constant" ? models::Disturbance::Kind::kConstant
           : kind == "sine"   ? models::Disturbance::Kind::kSine
                              : models::Disturbance::Kind::kNone;
  d.volts = map.Number("volts", 0.0);
  d.start_s = map.Number("start_s", default_start_s);
  d.frequency_Hz = map.Number("frequency_Hz", 0.0);
  if (d.kind == models::Disturbance::Kind::kSine) {
    map.Require(d.frequency_Hz > 0.0, "frequency_Hz", "> 0", d.frequency_Hz);
  }
  map.Finish();
  return d;
}

MetricsConfig ReadMetrics(YamlMap map, PlantKind plant) {
  MetricsConfig m;
  const auto band = LoopQuantity(map, "settling_band", plant);
  if (band) {
    m.settling_band = *band;
    map.Require(*band > 0.0, map.Has("settling_band_deg") ? "settling_band_deg" : "settling_band",
                "> 0", *band);
  }
  if (map.Has("settling_band_pct")) {
    if (band)
      map.Fail("settling_band_pct", "give either settling_band_pct or settling_band_deg, not both");
    m.settling_band_pct = map.Number("settling_band_pct", std::nullopt);
    map.Require(*m.settling_band_pct > 0.0, "settling_band_pct", "> 0", *m.settling_band_pct);
  } else {
    map.Number("settling_band_pct", 0.0);  // known key
    if (!band) m.settling_band_pct = 1.0;
  }
  m.steady_state_window_s = map.Number("steady_state_window_s", m.steady_state_window_s);
  m.late_window_s = map.Number("late_window_s", m.late_window_s);
  map.Require(m.late_window_s > 0.0, "late_window_s", "> 0", m.late_window_s);
  map.Require(m.steady_state_window_s > 0.0, "steady_state_window_s", "> 0",
              m.steady_state_window_s);
  YamlMap specs = map.Map("specs");
  auto optional_number = [&](const char* key) -> std::optional<double> {
    if (!specs.Has(key)) {
      specs.Number(key, 0.0);
      return std::nullopt;
    }
    return specs.Number(key, std::nullopt);
  };
  m.specs.settling_time_s = optional_number("settling_time_s");
  m.specs.overshoot_pct = optional_number("overshoot_pct");
  m.specs.rise_time_s = optional_number("rise_time_s");
  m.specs.disturbance_attenuation = optional_number("disturbance_attenuation");
  m.specs.noise_attenuation = optional_number("noise_attenuation");
  m.specs.steady_state_error = LoopQuantity(specs, "steady_state_error", plant);
  specs.Finish();
  map.Finish();
  return m;
}

Camera ReadCamera(YamlMap map) {
  Camera camera;
  const std::string preset = map.Choice("camera", {"front", "top", "iso"}, "iso");
  camera.preset = preset == "front" ? CameraPreset::kFront
                  : preset == "top" ? CameraPreset::kTop
                                    : CameraPreset::kIso;
  auto point = [&](const char* key) -> std::optional<std::array<double, 3>> {
    const std::vector<double> p = map.NumberList(key, true);
    if (p.empty()) return std::nullopt;
    if (p.size() != 3)
      map.Fail(key, fmt::format("expected [x, y, z] in m, got {} numbers", p.size()));
    return std::array<double, 3>{p[0], p[1], p[2]};
  };
  camera.eye = point("eye_m");
  camera.target = point("target_m");
  if (camera.eye.has_value() != camera.target.has_value()) {
    map.Fail(camera.eye ? "target_m" : "eye_m", "give eye_m and target_m together");
  }
  camera.field_of_view_deg = map.Number("field_of_view_deg", camera.field_of_view_deg);
  map.Require(camera.field_of_view_deg > 1.0 && camera.field_of_view_deg < 150.0,
              "field_of_view_deg", "in (1, 150)", camera.field_of_view_deg);
  map.Finish();
  return camera;
}

// Deep-merges `derived` over `base`: mappings merge key by key (unless their `type` differs),
// anything else replaces.
void MergeOver(YAML::Node base, const YAML::Node& derived, const std::string& prefix,
               const std::string& file, YamlSource& source) {
  for (const auto& entry : derived) {
    const std::string key = entry.first.Scalar();
    if (prefix.empty() && key == "extends") continue;
    const std::string path = prefix.empty() ? key : prefix + "." + key;
    // A section that changes its type (a PID replaced by state feedback) is a new section: none
    // of the base's keys belong to it.
    const bool retyped = base[key].IsMap() && entry.second.IsMap() && base[key]["type"] &&
                         entry.second["type"] &&
                         base[key]["type"].Scalar() != entry.second["type"].Scalar();
    if (base[key].IsMap() && entry.second.IsMap() && !retyped) {
      MergeOver(base[key], entry.second, path, file, source);
      continue;
    }
    base.remove(key);
    base.force_insert(entry.first, entry.second);  // keeps the key's own line and column
    source.Attribute(path, {file, true});
  }
}

YAML::Node ParseYaml(const std::string& text, const std::string& file) {
  return ParseYamlDocument(text, {file, true});
}

constexpr int kMaxExtendsDepth = 8;

// A scene may start from another: `extends: other.yaml` (relative to the scene's own folder).
YAML::Node ResolveExtends(const YAML::Node& root, const std::string& file, YamlSource& source,
                          int depth) {
  if (!root.IsMap() || !root["extends"]) {
    source.Attribute("", {file, true});
    return root;
  }
  const YAML::Node extends = root["extends"];
  const std::string location =
      fmt::format("{}:{}:{}", file, extends.Mark().line + 1, extends.Mark().column + 1);
  if (!extends.IsScalar()) throw ConfigError(location, "extends", "expected a scenario file name");
  if (depth >= kMaxExtendsDepth) {
    throw ConfigError(location, "extends",
                      fmt::format("more than {} levels of extends (a cycle?)", kMaxExtendsDepth));
  }
  const std::string base_file =
      (std::filesystem::path(file).parent_path() / extends.Scalar()).lexically_normal().string();
  RequireText(base_file, "extends");
  std::string text;
  try {
    text = ReadInputFile(base_file);
  } catch (const InputFileError& e) {
    throw ConfigError(location, "extends", fmt::format("'{}' {}", base_file, e.what()));
  }
  YAML::Node base = ResolveExtends(ParseYaml(text, base_file), base_file, source, depth + 1);
  if (!base.IsMap()) throw ConfigError(base_file, "(top level)", "expected a mapping");
  MergeOver(base, root, "", file, source);
  return base;
}

}  // namespace

ScenarioConfig LoadScenarioText(const std::string& text, const std::string& file,
                                const std::vector<std::string>& overrides,
                                std::set<std::string>* queried_keys) {
  YamlSource source;
  source.queried_keys = queried_keys;
  const YAML::Node parsed = ParseYaml(text, file);
  if (queried_keys && parsed.IsMap() && parsed["extends"]) queried_keys->insert("extends");
  YAML::Node root = ResolveExtends(parsed, file, source, 0);
  if (!root.IsMap()) {
    throw ConfigError(file, "(top level)",
                      "expected a mapping with plant, reference, controller, ...");
  }
  for (const std::string& o : overrides) ApplyOverride(root, o, source);

  ScenarioConfig config;
  config.source_file = file;
  YAML::Emitter emitter;
  emitter << root;
  config.resolved_yaml = emitter.c_str();

  YamlMap top(root, "", source);
  config.name = top.Text("name", "");
  config.time = ReadTime(top.Map("simulation"));
  YamlMap plant = top.Map("plant");
  const std::string plant_type = plant.Choice("type", {"servo", "maglev"}, std::nullopt);
  config.plant = plant_type == "maglev" ? PlantKind::kMaglev : PlantKind::kServo;
  config.reference = ReadReference(top.Map("reference"), config.plant);
  const models::Disturbance disturbance =
      ReadDisturbance(top.Map("disturbance"), config.reference.step_time_s());
  double command_min = 0.0, command_max = 0.0;
  controllers::StateSpace design_model;
  if (config.plant == PlantKind::kServo) {
    const ServoReading servo = ReadServo(plant, config.time.physics_step_s);
    design_model = ServoLoopModel(servo.nominal);
    config.servo = WithModelError(servo.nominal, servo.a_scale);
    config.servo_a_scale = servo.a_scale;
    config.servo.disturbance = disturbance;
    command_min = -config.servo.amplifier_limit_V;
    command_max = config.servo.amplifier_limit_V;
  } else {
    config.maglev = ReadMaglev(plant);
    config.maglev.sample_period_s = config.time.control_period_s;
    config.maglev.disturbance = disturbance;
    design_model = MaglevLoopModel(config.maglev);
    // The controller works on deviations from the operating point's voltage.
    const double v_eq = config.maglev.nominal_voltage_V;
    command_min = config.maglev.amplifier_min_V - v_eq;
    command_max = config.maglev.amplifier_max_V - v_eq;
  }
  config.controller = ReadController(top.Map("controller"), command_min, command_max, design_model);
  config.metrics = ReadMetrics(top.Map("metrics"), config.plant);
  config.camera = ReadCamera(top.Map("render"));
  top.Finish();
  return config;
}

ScenarioConfig LoadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  RequireText(path, "(scenario file name)");
  std::string text;
  try {
    text = ReadInputFile(path);
  } catch (const InputFileError& e) {
    throw ConfigError(path, "(file)", std::string("the scenario file ") + e.what());
  }
  return LoadScenarioText(text, path, overrides);
}

}  // namespace gearsim::sim
