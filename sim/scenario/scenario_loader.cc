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
  // The first key the override makes: everything from there down is the override's, so an error
  // about it (a misspelt section, say) names the --set, not the file.
  std::string created;
  std::string prefix;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    prefix += (i ? "." : "") + keys[i];
    if (created.empty() && !chain.back()[keys[i]]) created = prefix;
    if (i + 1 == keys.size()) break;
    YAML::Node next = chain.back()[keys[i]];
    if (next && !next.IsMap() && !next.IsNull()) {
      throw ConfigError("--set " + text, path, fmt::format("'{}' is not a mapping", keys[i]));
    }
    chain.push_back(next);
  }
  chain.back()[keys.back()] = value;
  source.Attribute(created.empty() ? path : created, origin);
}

// `play_given`: whether the file gave a backlash_deg (or _rad) other than 0, which the teeth law
// turns into a thinning.
// The gearhead reads the same keys as a mesh, without the teeth law's centre distance.
MeshSpec ReadMesh(YamlMap& map, bool* play_given = nullptr, bool gearhead = false) {
  MeshSpec mesh;
  const auto backlash = map.Angle("backlash", map.Range("backlash"));
  mesh.backlash_rad = backlash.value_or(0.0);
  // 0 leaves a teeth mesh's play to its thinnings (a base scene's ideal mesh says 0).
  if (play_given) *play_given = backlash.value_or(0.0) != 0.0;
  const std::string law = map.Choice("law", {"dead_zone", "elastic", "teeth"}, "dead_zone");
  mesh.law = law == "elastic" ? ContactLaw::kElastic
             : law == "teeth" ? ContactLaw::kTeeth
                              : ContactLaw::kDeadZone;
  if (!gearhead) {
    mesh.centre_distance_error_m =
        map.Length("centre_distance_error", map.Range("centre_distance_error")).value_or(0.0);
  }
  if (mesh.law != ContactLaw::kTeeth && mesh.centre_distance_error_m != 0.0) {
    map.Fail(map.GivenAs("centre_distance_error_m"),
             "only the teeth law has a centre distance; the lumped laws take backlash_deg");
  }
  mesh.restitution = map.Number("restitution", 0.0, map.Range("restitution"));
  const bool elastic = mesh.law == ContactLaw::kElastic;
  mesh.stiffness_Nm_per_rad =
      map.Number("stiffness_Nm_per_rad", elastic ? std::nullopt : std::optional(0.0),
                 elastic ? AboveUpTo(0.0, 1e9) : Closed(0.0, 1e9));
  mesh.damping_Nm_s_per_rad =
      map.Number("damping_Nm_s_per_rad", 0.0, map.Range("damping_Nm_s_per_rad"));
  map.Finish();
  return mesh;
}

GearSpec ReadGear(YamlMap map) {
  GearSpec gear;
  gear.teeth = map.Integer("teeth", gear.teeth, map.Range("teeth"));
  gear.module_m = map.Length("module", map.Range("module")).value_or(gear.module_m);
  gear.face_width_m = map.Length("face_width", map.Range("face_width")).value_or(gear.face_width_m);
  gear.pressure_angle_rad =
      map.Angle("pressure_angle", map.Range("pressure_angle")).value_or(gear.pressure_angle_rad);
  gear.addendum_coefficient = map.Number("addendum_coefficient", gear.addendum_coefficient,
                                         map.Range("addendum_coefficient"));
  gear.dedendum_coefficient = map.Number("dedendum_coefficient", gear.dedendum_coefficient,
                                         map.Range("dedendum_coefficient"));
  gear.profile_shift = map.Number("profile_shift", gear.profile_shift, map.Range("profile_shift"));
  gear.thinning_m = map.Length("thinning", map.Range("thinning")).value_or(0.0);
  gear.mass_kg = map.Number("mass_kg", gear.mass_kg, map.Range("mass_kg"));
  if (map.Has("inertia_kg_m2")) {
    gear.inertia_kg_m2 = map.Number("inertia_kg_m2", std::nullopt, map.Range("inertia_kg_m2"));
  } else {
    map.Number("inertia_kg_m2", 0.0);  // known key
  }
  map.Finish();
  return gear;
}

void ReadToothContact(YamlMap map, models::ToothContactSettings& t) {
  t.world_scale = map.Number("world_scale", t.world_scale, map.Range("world_scale"));
  t.margin_m = map.Length("margin", map.Range("margin")).value_or(t.margin_m);
  t.erp = map.Number("erp", t.erp, map.Range("erp"));
  t.contact_band_m =
      map.Length("contact_band", map.Range("contact_band")).value_or(t.contact_band_m);
  t.solver_iterations =
      map.Integer("solver_iterations", t.solver_iterations, map.Range("solver_iterations"));
  map.Finish();
}

// The teeth law's play follows from the geometry. backlash_deg (not 0) may stand in for the
// thinning of the mesh's outer wheel (the motor gear for motor_load, the sensor gear for
// load_sensor: the load gear is in both meshes); without it the thinnings given are used. Either
// way the mesh's backlash_rad becomes the computed play. A thinning on a wheel no tooth mesh uses
// is refused.
void ResolveToothPlay(YamlMap& plant, YamlMap& mesh_map, bool play_given, models::Mesh mesh,
                      models::GearTrainParams& train) {
  YamlMap gears = plant.Map("gears");
  const bool motor_load = mesh == models::Mesh::kMotorLoad;
  MeshSpec& spec = motor_load ? train.motor_load : train.load_sensor;
  GearSpec& outer = motor_load ? train.motor_gear : train.sensor_gear;
  const char* outer_name = motor_load ? "motor" : "sensor";
  YamlMap outer_map = gears.Map(outer_name);
  const bool teeth = spec.law == ContactLaw::kTeeth;
  const bool load_in_teeth = train.has_tooth_contact();
  if (!teeth && outer.thinning_m != 0.0) {
    outer_map.Fail(outer_map.GivenAs("thinning_m"),
                   fmt::format("only the teeth law thins teeth; meshes.{} has law dead_zone or "
                               "elastic and takes backlash_deg",
                               models::kMeshNames[static_cast<int>(mesh)]));
  }
  if (!motor_load && !load_in_teeth && train.load_gear.thinning_m != 0.0) {
    YamlMap load_map = gears.Map("load");
    load_map.Fail(load_map.GivenAs("thinning_m"),
                  "only the teeth law thins teeth, and no mesh of the load gear uses it");
  }
  if (!teeth) return;
  if (play_given && outer.thinning_m != 0.0) {
    mesh_map.Fail(mesh_map.GivenAs("backlash_rad"),
                  fmt::format("with law teeth the play comes from the teeth: give backlash_deg or "
                              "gears.{}.thinning_mm, not both",
                              outer_name));
  }
  if (play_given) {
    const double wanted = spec.backlash_rad;
    outer.thinning_m = 0.0;
    ValidateAt(mesh_map, [&] {
      outer.thinning_m = gearsim::ThinningForPlay(motor_load ? train.motor_gear : train.load_gear,
                                                  motor_load ? train.load_gear : train.sensor_gear,
                                                  spec.centre_distance_error_m, wanted,
                                                  /*thin_the_driver=*/motor_load);
      if (outer.thinning_m < 0.0) {
        throw std::invalid_argument(fmt::format(
            "backlash_rad: {:g} deg is less than the centre distance error alone gives; a thinning "
            "cannot be negative",
            RadToDeg(wanted)));
      }
    });
  }
  ValidateAt(plant, [&] {
    outer.Validate(std::string("gears.") + outer_name);
    spec.backlash_rad = models::MeshGeometryOf(train, mesh).play_at_driven_rad;
  });
}

// The largest loop quantity a key may give, in the edge unit: ten turns of the load gear (its
// potentiometer reads less than one), or the maglev's longest floor gap.
double LoopLimit(PlantKind plant) { return plant == PlantKind::kServo ? 3600.0 : 5000.0; }
// A level or step of the loop's output, either sign; and a tolerance or band, above 0 (or from
// 0 when `zero_ok`), each within LoopLimit.
Bounds LoopLevel(PlantKind plant) { return Closed(-LoopLimit(plant), LoopLimit(plant)); }
Bounds LoopTolerance(PlantKind plant, bool zero_ok) {
  return zero_ok ? Closed(0.0, LoopLimit(plant)) : AboveUpTo(0.0, LoopLimit(plant));
}

// The loop's output quantity in a key: an angle for the servo, a length for the maglev.
std::optional<double> LoopQuantity(YamlMap& map, const std::string& base, PlantKind plant,
                                   const Bounds& edge_bounds) {
  return plant == PlantKind::kServo ? map.Angle(base, edge_bounds) : map.Length(base, edge_bounds);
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
  std::vector<std::string> warnings;
};

// Model error a = s a_nom (a = A[1][1] = -(b_eq + (N k)^2 / R) / J_eq) with B unchanged: extra
// viscous friction (s - 1) |a_nom| J_eq on the load axis.
models::ServoParams WithModelError(const models::ServoParams& nominal, double a_scale) {
  const models::ServoLinearModel m = models::LinearizeServo(nominal);
  models::ServoParams actual = nominal;
  actual.train.load_friction_Nm_s_per_rad += (a_scale - 1.0) * -m.a_per_s * m.j_eq_kg_m2;
  return actual;
}

ServoReading ReadServo(YamlMap plant, const TimeConfig& time) {
  const double physics_step_s = time.physics_step_s, duration_s = time.duration_s;
  ServoReading reading;
  models::ServoParams& servo = reading.nominal;

  YamlMap motor = plant.Map("motor");
  servo.motor.resistance_ohm =
      motor.Number("resistance_ohm", servo.motor.resistance_ohm, motor.Range("resistance_ohm"));
  servo.motor.inductance_H =
      motor.Number("inductance_H", servo.motor.inductance_H, motor.Range("inductance_H"));
  servo.motor.torque_constant_Nm_per_A =
      motor.Number("torque_constant_Nm_per_A", servo.motor.torque_constant_Nm_per_A,
                   motor.Range("torque_constant_Nm_per_A"));
  models::GearTrainParams& train = servo.train;
  train.rotor_inertia_kg_m2 = motor.Number("rotor_inertia_kg_m2", train.rotor_inertia_kg_m2,
                                           motor.Range("rotor_inertia_kg_m2"));
  train.rotor_friction_Nm_s_per_rad =
      motor.Number("friction_Nm_s_per_rad", train.rotor_friction_Nm_s_per_rad,
                   motor.Range("friction_Nm_s_per_rad"));
  motor.Finish();

  YamlMap gearhead = plant.Map("gearhead");
  train.gearhead_ratio = gearhead.Number("ratio", train.gearhead_ratio, gearhead.Range("ratio"));
  train.gearhead = ReadMesh(gearhead, nullptr, /*gearhead=*/true);  // plus ratio
  if (train.gearhead.law == ContactLaw::kTeeth) {
    gearhead.Fail("law",
                  "the gearhead is inside the motor and has no teeth here; expected "
                  "dead_zone or elastic");
  }

  YamlMap gears = plant.Map("gears");
  train.motor_gear = ReadGear(gears.Map("motor"));
  train.load_gear = ReadGear(gears.Map("load"));
  train.sensor_gear = ReadGear(gears.Map("sensor"));
  gears.Finish();

  const std::string mode =
      plant.Choice("inertia_mode", {"reflected_total", "per_wheel"}, "reflected_total");
  train.inertia_mode =
      mode == "per_wheel" ? models::InertiaMode::kPerWheel : models::InertiaMode::kReflectedTotal;
  train.load_axis_inertia_kg_m2 = plant.Number("load_inertia_kg_m2", train.load_axis_inertia_kg_m2,
                                               plant.Range("load_inertia_kg_m2"));
  train.load_friction_Nm_s_per_rad =
      plant.Number("load_friction_Nm_s_per_rad", train.load_friction_Nm_s_per_rad,
                   plant.Range("load_friction_Nm_s_per_rad"));
  train.solver_iterations =
      plant.Integer("solver_iterations", train.solver_iterations, plant.Range("solver_iterations"));

  YamlMap meshes = plant.Map("meshes");
  YamlMap motor_load = meshes.Map("motor_load");
  YamlMap load_sensor = meshes.Map("load_sensor");
  bool motor_load_play = false, load_sensor_play = false;
  train.motor_load = ReadMesh(motor_load, &motor_load_play);
  train.load_sensor = ReadMesh(load_sensor, &load_sensor_play);
  meshes.Finish();
  ReadToothContact(plant.Map("tooth_contact"), train.tooth_contact);
  ResolveToothPlay(plant, motor_load, motor_load_play, models::Mesh::kMotorLoad, train);
  ResolveToothPlay(plant, load_sensor, load_sensor_play, models::Mesh::kLoadSensor, train);

  YamlMap sensor = plant.Map("sensor");
  servo.sensor.gain_V_per_rad =
      sensor.Number("gain_V_per_rad", servo.sensor.gain_V_per_rad, sensor.Range("gain_V_per_rad"));
  servo.sensor.adc_bits =
      sensor.Integer("adc_bits", servo.sensor.adc_bits, sensor.Range("adc_bits"));
  servo.sensor.adc_range_V =
      sensor.Number("adc_range_V", servo.sensor.adc_range_V, sensor.Range("adc_range_V"));
  servo.sensor.noise_std_V =
      sensor.Number("noise_std_V", servo.sensor.noise_std_V, sensor.Range("noise_std_V"));
  servo.sensor.seed = static_cast<std::uint64_t>(
      sensor.Integer("seed", static_cast<int>(servo.sensor.seed), sensor.Range("seed")));
  ValidateAt(sensor, [&] { servo.sensor.Validate(); });
  sensor.Finish();

  YamlMap amplifier = plant.Map("amplifier");
  servo.amplifier_limit_V =
      amplifier.Number("limit_V", servo.amplifier_limit_V, amplifier.Range("limit_V"));
  amplifier.Finish();

  ValidateAt(plant, [&] { train.Validate(physics_step_s); });
  for (auto [mesh, map] : {std::pair{models::Mesh::kMotorLoad, &motor_load},
                           std::pair{models::Mesh::kLoadSensor, &load_sensor}}) {
    const double wn_dt = train.ElasticWnDt(mesh, physics_step_s);
    if (wn_dt <= models::kAccurateElasticWnDt) continue;
    const std::string key = "stiffness_Nm_per_rad";
    reading.warnings.push_back(fmt::format(
        "{}: {}: w_n dt = {:.3g} at physics_step_s = {:g} is stable (below 1) but not accurate: "
        "a hunting period within about 0.1 % needs w_n dt <= {} (physics_step_s <= {:.2g} s, or "
        "a softer contact; docs/model.md section 4)",
        map->LocationOf(key), map->PathOf(key), wn_dt, physics_step_s, models::kAccurateElasticWnDt,
        physics_step_s * models::kAccurateElasticWnDt / wn_dt));
  }
  YamlMap kick = plant.Map("load_kick");
  servo.load_kick.time_s = kick.Number("time_s", 0.0, FromBelow(0.0, duration_s));
  // deg/s, or rad/s (the recorded scenario's key: a record must load back bit for bit).
  if (kick.Has("speed_deg_s") && kick.Has("speed_rad_s")) {
    kick.Fail("speed_rad_s", "give either speed_deg_s or speed_rad_s, not both");
  }
  servo.load_kick.speed_rad_s =
      kick.Has("speed_rad_s")
          ? kick.Number("speed_rad_s", std::nullopt,
                        kick.Range("speed_deg_s").Scaled(DegToRad(1.0)))
          : DegToRad(kick.Number("speed_deg_s", 0.0, kick.Range("speed_deg_s")));
  kick.Number("speed_rad_s", 0.0);  // known key
  kick.Finish();
  YamlMap error = plant.Map("model_error");
  reading.a_scale = error.Number("a_scale", 1.0, error.Range("a_scale"));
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
  // The friction the error adds must be one the physics step can integrate: the range's top is
  // then the largest scale it can (found by bisection; the nominal train passed its check above).
  auto integrable = [&](double scale) {
    try {
      WithModelError(servo, scale).train.Validate(physics_step_s);
      return true;
    } catch (const std::invalid_argument&) {
      return false;
    }
  };
  if (!integrable(reading.a_scale)) {
    double ok = std::min(1.0, lowest), bad = reading.a_scale;
    for (int i = 0; i < 100 && bad - ok > 1e-12 * ok; ++i) {
      const double mid = 0.5 * (ok + bad);
      (integrable(mid) ? ok : bad) = mid;
    }
    // Six digits, rounded down: the top as printed is accepted.
    const double digit = std::pow(10.0, std::floor(std::log10(ok)) - 5.0);
    ok = std::floor(ok / digit) * digit;
    error.Fail("a_scale",
               fmt::format("must be in [{:.6g}, {:.6g}] with physics_step_s = {:g}: beyond, the "
                           "load friction it adds is more than one physics step can integrate "
                           "(b dt / J <= 1, docs/model.md section 4); got {:g}",
                           lowest, ok, physics_step_s, reading.a_scale));
  }
  error.Finish();
  plant.Finish();
  return reading;
}

models::MaglevParams ReadMaglev(YamlMap plant, const TimeConfig& time) {
  models::MaglevParams p;
  // the values of docs/model.md plus the per-student offsets alpha, beta, gamma.
  p.mass_kg = plant.Number("mass_kg", p.mass_kg, plant.Range("mass_kg"));
  // A per-student offset moves its parameter (each within its own range, so that no two huge
  // values cancel); the sum must stay in the parameter's range.
  auto with_offset = [&](const char* key, double value, const char* offset_key) {
    const Bounds bounds = plant.Range(key);
    const double sum =
        plant.Number(key, value, bounds) + plant.Number(offset_key, 0.0, plant.Range(offset_key));
    if (!bounds.Contains(sum)) {
      plant.Fail(plant.Has(offset_key) ? offset_key : key,
                 fmt::format("{} + {} must be in {}, got {}", key, offset_key, bounds.Text(), sum));
    }
    return sum;
  };
  p.inductance_H = with_offset("inductance_H", p.inductance_H, "alpha_H");
  p.resistance_ohm = with_offset("resistance_ohm", p.resistance_ohm, "beta_ohm");
  p.force_constant_N_m2_per_A2 =
      with_offset("force_constant_N_m2_per_A2", p.force_constant_N_m2_per_A2, "gamma_N_m2_per_A2");
  p.damping_N_s_per_m =
      plant.Number("damping_N_s_per_m", p.damping_N_s_per_m, plant.Range("damping_N_s_per_m"));
  p.gravity_m_s2 = plant.Number("gravity_m_s2", p.gravity_m_s2, plant.Range("gravity_m_s2"));
  p.ball_radius_m =
      plant.Length("ball_radius", plant.Range("ball_radius")).value_or(p.ball_radius_m);
  p.floor_gap_m = plant.Length("floor_gap", plant.Range("floor_gap")).value_or(p.floor_gap_m);
  p.min_gap_m = plant.Length("min_gap", plant.Range("min_gap")).value_or(p.min_gap_m);
  p.restitution = plant.Number("restitution", p.restitution, plant.Range("restitution"));
  YamlMap amplifier = plant.Map("amplifier");
  p.amplifier_min_V = amplifier.Number("min_V", p.amplifier_min_V, amplifier.Range("min_V"));
  p.amplifier_max_V = amplifier.Number("max_V", p.amplifier_max_V, amplifier.Range("max_V"));
  if (!(p.amplifier_min_V < p.amplifier_max_V)) {
    amplifier.Fail("max_V", fmt::format("must be above min_V = {}, got {}", p.amplifier_min_V,
                                        p.amplifier_max_V));
  }
  amplifier.Finish();
  // The operating point must be one the driver can hold, with room to correct both ways.
  p.nominal_voltage_V =
      plant.Number("nominal_voltage_V", p.nominal_voltage_V,
                   {std::max(p.amplifier_min_V, 0.0), p.amplifier_max_V, true, true});
  YamlMap sensor = plant.Map("sensor");
  const std::string noise =
      sensor.Choice("noise", {"none", "white", "band_limited", "sine"}, "none");
  using NoiseKind = models::PositionNoiseParams::Kind;
  p.sensor_noise.kind = noise == "white"          ? NoiseKind::kWhite
                        : noise == "band_limited" ? NoiseKind::kBandLimited
                        : noise == "sine"         ? NoiseKind::kSine
                                                  : NoiseKind::kNone;
  p.sensor_noise.level_m = sensor.Length("level", sensor.Range("level")).value_or(0.0);
  // The sensor is sampled once a control period: a tone or band above its Nyquist frequency
  // would only alias.
  const Bounds below_nyquist = FromBelow(0.0, 0.5 / time.control_period_s);
  p.sensor_noise.frequency_Hz = sensor.Number("frequency_Hz", 0.0, below_nyquist);
  p.sensor_noise.cutoff_Hz = sensor.Number("cutoff_Hz", 0.0, below_nyquist);
  if (p.sensor_noise.kind == NoiseKind::kSine) {
    sensor.Require(p.sensor_noise.frequency_Hz > 0.0, "frequency_Hz", "> 0 for sine noise",
                   p.sensor_noise.frequency_Hz);
  }
  if (p.sensor_noise.kind == NoiseKind::kBandLimited) {
    sensor.Require(p.sensor_noise.cutoff_Hz > 0.0, "cutoff_Hz", "> 0 for band-limited noise",
                   p.sensor_noise.cutoff_Hz);
  }
  p.sensor_noise.seed = static_cast<std::uint64_t>(
      sensor.Integer("seed", static_cast<int>(p.sensor_noise.seed), sensor.Range("seed")));
  sensor.Finish();
  YamlMap initial = plant.Map("initial");
  const auto offset = initial.Length("offset", initial.Range("offset"));
  const auto gap = initial.Length("gap", initial.Range("gap"));  // then inside the room below
  if (offset && gap)
    initial.Fail("gap_mm", "give either offset_mm (from h_eq) or gap_mm, not both");
  p.initial_speed_m_s = initial.Number("speed_m_s", 0.0, initial.Range("speed_m_s"));
  if (initial.Has("current_A")) {
    p.initial_current_A = initial.Number("current_A", std::nullopt, initial.Range("current_A"));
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

TimeConfig ReadTime(YamlMap map, PlantKind plant) {
  TimeConfig time;
  time.duration_s = map.Number("duration_s", time.duration_s, map.Range("duration_s"));
  time.physics_step_s =
      map.Number("physics_step_s", time.physics_step_s, map.Range("physics_step_s"));
  time.control_period_s =
      map.Number("control_period_s", time.control_period_s, map.Range("control_period_s"));
  // Whole multiples: the controller acts every `substeps` physics steps, and the run ends on a
  // control step, so the duration recorded is the duration run.
  auto multiple = [&](const char* key, double value, double unit, const char* unit_key) {
    const double ratio = value / unit;
    const long count = std::lround(ratio);
    if (count < 1 || std::abs(ratio - count) > 1e-9 * ratio) {
      map.Fail(key, fmt::format("must be an integer multiple of {} = {:g}, got {:g}", unit_key,
                                unit, value));
    }
    return count;
  };
  time.substeps = static_cast<int>(
      multiple("control_period_s", time.control_period_s, time.physics_step_s, "physics_step_s"));
  const long periods =
      multiple("duration_s", time.duration_s, time.control_period_s, "control_period_s");
  if (periods < kMinControlPeriods) {
    map.Fail("duration_s",
             fmt::format("must last at least {} control periods ({:g} s), got {:g} s",
                         kMinControlPeriods, kMinControlPeriods * time.control_period_s,
                         time.duration_s));
  }
  time.max_physics_steps =
      map.Number("max_physics_steps", time.max_physics_steps, map.Range("max_physics_steps"));
  // The servo's default is second order; the maglev has only Bullet's own scheme.
  const std::string scheme =
      map.Choice("step_scheme", {"symplectic_euler", "leapfrog"},
                 plant == PlantKind::kMaglev ? "symplectic_euler" : "leapfrog");
  if (scheme == "leapfrog" && plant == PlantKind::kMaglev) {
    map.Fail("step_scheme",
             "leapfrog is the servo's (its motor torque depends on the speed); the maglev runs "
             "symplectic_euler");
  }
  time.step_scheme =
      scheme == "leapfrog" ? models::StepScheme::kLeapfrog : models::StepScheme::kSymplecticEuler;
  if (plant == PlantKind::kServo) {
    time.merge_rigid_ratios = map.Choice("rigid_ratios", {"merged", "rows"}, "merged") == "merged";
  }
  const double physics_steps = static_cast<double>(periods) * time.substeps;
  if (physics_steps > time.max_physics_steps) {
    map.Fail("duration_s",
             fmt::format("would take {:.3g} physics steps (duration_s / physics_step_s); the limit "
                         "is {:.3g} (simulation.max_physics_steps, at most {:.0e})",
                         physics_steps, time.max_physics_steps, kPhysicsStepsCeiling));
  }
  if (periods > kMaxControlSteps) {
    map.Fail("duration_s",
             fmt::format("would record {:.3g} control periods (duration_s / control_period_s); "
                         "the time series holds at most {:.0e} rows",
                         static_cast<double>(periods), static_cast<double>(kMaxControlSteps)));
  }
  map.Finish();
  return time;
}

// The reference changes while the run lasts, leaving the metrics' steady-state window after its
// last change: a step after the end would "settle" at once and pass every spec.
Reference ReadReference(YamlMap map, PlantKind plant, const TimeConfig& time,
                        double steady_state_window_s) {
  const double latest = time.duration_s - steady_state_window_s;
  auto check_time = [&](YamlMap& item, double time_s) {
    // A relative allowance for the rounding of duration - window (0.12 - 0.02 > 0.1).
    if (time_s >= 0.0 && time_s <= latest + 1e-12 * time.duration_s) return;
    item.Fail("time_s",
              fmt::format("must be in [0, {:g}] s: a change of the reference must leave "
                          "metrics.steady_state_window_s = {:g} s before the end of the "
                          "run at {:g} s, got {:g}",
                          std::max(latest, 0.0), steady_state_window_s, time.duration_s, time_s));
  };
  Reference r;
  const std::string unit = UnitsOf(plant).edge;
  const std::string kind = map.Choice("type", {"step", "steps", "sine"}, std::nullopt);
  if (kind == "step") {
    r.kind = Reference::Kind::kStep;
    const double time_s = map.Number("time_s", 1.0, map.Range("time_s"));
    check_time(map, time_s);
    const auto amplitude = LoopQuantity(map, "amplitude", plant, LoopLevel(plant));
    if (!amplitude) MissingLoopQuantity(map, "amplitude", plant, "the step size");
    r.steps = {{time_s, *amplitude}};
  } else if (kind == "steps") {
    r.kind = Reference::Kind::kSteps;
    std::vector<YamlMap> items = map.MapList("steps");
    if (items.size() > kMaxReferenceSteps) {
      map.Fail("steps", fmt::format("at most {} steps, got {}", kMaxReferenceSteps, items.size()));
    }
    for (YamlMap& item : items) {
      Reference::Step step;
      step.time_s = item.Number("time_s", std::nullopt, item.Range("time_s"));
      check_time(item, step.time_s);
      const auto value = LoopQuantity(item, "value", plant, LoopLevel(plant));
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
    r.amplitude = LoopQuantity(map, "amplitude", plant, LoopLevel(plant)).value_or(0.0);
    r.offset = LoopQuantity(map, "offset", plant, LoopLevel(plant)).value_or(0.0);
    // Sampled once a control period, a tone at or above the Nyquist frequency is not a sine.
    const double nyquist_Hz = 0.5 / time.control_period_s;
    r.frequency_Hz = map.Number("frequency_Hz", std::nullopt);
    map.Require(r.frequency_Hz > 0.0 && r.frequency_Hz < nyquist_Hz, "frequency_Hz",
                fmt::format("in (0, {:g}) (below the Nyquist frequency 1 / (2 control_period_s))",
                            nyquist_Hz),
                r.frequency_Hz);
    r.start_s = map.Number("time_s", 1.0, map.Range("time_s"));
    check_time(map, r.start_s);
  }
  map.Finish();
  return r;
}

models::Disturbance ReadDisturbance(YamlMap map, double default_start_s, const TimeConfig& time) {
  models::Disturbance d;
  const std::string kind = map.Choice("type", {"none", "constant", "sine"}, "none");
  d.kind = kind == "constant" ? models::Disturbance::Kind::kConstant
           : kind == "sine"   ? models::Disturbance::Kind::kSine
                              : models::Disturbance::Kind::kNone;
  d.volts = map.Number("volts", 0.0, map.Range("volts"));
  // A start after the end is allowed: a short run of a scene (a video's first 0.2 s) simply ends
  // before its disturbance begins, and no metric pretends otherwise.
  d.start_s = map.Number("start_s", default_start_s, map.Range("start_s"));
  // Applied every physics step: below that rate's Nyquist frequency.
  const double nyquist_Hz = 0.5 / time.physics_step_s;
  d.frequency_Hz = map.Number("frequency_Hz", 0.0, FromBelow(0.0, nyquist_Hz));
  if (d.kind == models::Disturbance::Kind::kSine) {
    map.Require(d.frequency_Hz > 0.0, "frequency_Hz", "> 0", d.frequency_Hz);
  }
  map.Finish();
  return d;
}

MetricsConfig ReadMetrics(YamlMap map, PlantKind plant, const TimeConfig& time) {
  MetricsConfig m;
  const auto band = LoopQuantity(map, "settling_band", plant, LoopTolerance(plant, false));
  if (band) m.settling_band = *band;
  if (map.Has("settling_band_pct")) {
    if (band)
      map.Fail("settling_band_pct", "give either settling_band_pct or settling_band_deg, not both");
    m.settling_band_pct =
        map.Number("settling_band_pct", std::nullopt, map.Range("settling_band_pct"));
  } else {
    map.Number("settling_band_pct", 0.0);  // known key
    if (!band) m.settling_band_pct = 1.0;
  }
  // Windows at the end of the run, each at least one control period and inside the run.
  const Bounds inside = Closed(time.control_period_s, time.duration_s);
  m.steady_state_window_s = map.Number("steady_state_window_s", m.steady_state_window_s, inside);
  m.late_window_s = map.Number("late_window_s", m.late_window_s, inside);
  m.resolution_of_step =
      map.Number("resolution_of_step", m.resolution_of_step, map.Range("resolution_of_step"));
  m.record_raw_values = map.Choice("raw_values", {"omit", "record"}, "omit") == "record";
  YamlMap specs = map.Map("specs");
  // Every spec is an upper limit: a negative one could never be met.
  auto optional_number = [&](const char* key) -> std::optional<double> {
    if (!specs.Has(key)) {
      specs.Number(key, 0.0);
      return std::nullopt;
    }
    return specs.Number(key, std::nullopt, specs.Range(key));
  };
  m.specs.settling_time_s = optional_number("settling_time_s");
  m.specs.overshoot_pct = optional_number("overshoot_pct");
  m.specs.rise_time_s = optional_number("rise_time_s");
  m.specs.disturbance_attenuation = optional_number("disturbance_attenuation");
  m.specs.noise_attenuation = optional_number("noise_attenuation");
  m.specs.steady_state_error =
      LoopQuantity(specs, "steady_state_error", plant, LoopTolerance(plant, true));
  // The bands end below the control rate's Nyquist frequency, where the sampled loop ends.
  const Bounds below_nyquist{0.0, 0.5 / time.control_period_s, true, true};
  for (auto [key, value] : {std::pair{"disturbance_below_Hz", &m.specs.disturbance_below_Hz},
                            std::pair{"noise_above_Hz", &m.specs.noise_above_Hz}}) {
    if (specs.Has(key)) {
      *value = specs.Number(key, std::nullopt, below_nyquist);
    } else {
      specs.Number(key, 0.0);  // known key
    }
  }
  specs.Finish();
  map.Finish();
  return m;
}

// The `render:` section: the camera, and the OpenGL back end that draws.
Camera ReadCamera(YamlMap& map) {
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
    for (double x : p) {
      map.Require(std::abs(x) <= 100.0, key, "coordinates in [-100, 100] m", x);
    }
    return std::array<double, 3>{p[0], p[1], p[2]};
  };
  camera.eye = point("eye_m");
  camera.target = point("target_m");
  if (camera.eye.has_value() != camera.target.has_value()) {
    map.Fail(camera.eye ? "target_m" : "eye_m", "give eye_m and target_m together");
  }
  if (camera.eye && *camera.eye == *camera.target) {
    map.Fail("target_m", "must differ from eye_m: the camera needs a direction");
  }
  camera.field_of_view_deg =
      map.Number("field_of_view_deg", camera.field_of_view_deg, map.Range("field_of_view_deg"));
  return camera;
}

// Where a document that is not a mapping starts: its node, or line 1 of an empty file.
std::string TopLocation(const std::string& file, const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.is_null() ? file + ":1:1"
                        : fmt::format("{}:{}:{}", file, mark.line + 1, mark.column + 1);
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
  if (!base.IsMap()) {
    throw ConfigError(TopLocation(base_file, base), "(top level)", "expected a mapping");
  }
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
    throw ConfigError(TopLocation(file, root), "(top level)",
                      "expected a mapping with plant, reference, controller, ...");
  }
  for (const std::string& o : overrides) ApplyOverride(root, o, source);

  ScenarioConfig config;
  config.source_file = file;
  config.resolved_tree = std::make_shared<const YAML::Node>(YAML::Clone(root));

  YamlMap top(root, "", source);
  config.name = top.Text("name", "");
  YamlMap plant = top.Map("plant");
  const std::string plant_type = plant.Choice("type", {"servo", "maglev"}, std::nullopt);
  config.plant = plant_type == "maglev" ? PlantKind::kMaglev : PlantKind::kServo;
  config.time = ReadTime(top.Map("simulation"), config.plant);
  config.metrics = ReadMetrics(top.Map("metrics"), config.plant, config.time);
  config.reference = ReadReference(top.Map("reference"), config.plant, config.time,
                                   config.metrics.steady_state_window_s);
  const models::Disturbance disturbance =
      ReadDisturbance(top.Map("disturbance"), config.reference.step_time_s(), config.time);
  double command_min = 0.0, command_max = 0.0;
  controllers::StateSpace design_model;
  if (config.plant == PlantKind::kServo) {
    const ServoReading servo = ReadServo(plant, config.time);
    config.warnings = servo.warnings;
    design_model = ServoLoopModel(servo.nominal);
    config.servo_nominal = servo.nominal;
    config.servo = WithModelError(servo.nominal, servo.a_scale);
    config.servo_a_scale = servo.a_scale;
    config.servo.disturbance = disturbance;
    config.servo.train.step_scheme = config.time.step_scheme;
    config.servo.train.merge_rigid_ratios = config.time.merge_rigid_ratios;
    command_min = -config.servo.amplifier_limit_V;
    command_max = config.servo.amplifier_limit_V;
  } else {
    config.maglev = ReadMaglev(plant, config.time);
    config.maglev.sample_period_s = config.time.control_period_s;
    config.maglev.disturbance = disturbance;
    design_model = MaglevLoopModel(config.maglev);
    // The controller works on deviations from the operating point's voltage.
    const double v_eq = config.maglev.nominal_voltage_V;
    command_min = config.maglev.amplifier_min_V - v_eq;
    command_max = config.maglev.amplifier_max_V - v_eq;
  }
  config.controller = ReadController(top.Map("controller"), command_min, command_max, design_model,
                                     config.time.control_period_s);
  YamlMap render = top.Map("render");
  config.camera = ReadCamera(render);
  config.gl = render.Choice("gl", {"osmesa", "egl"}, "osmesa") == "egl" ? GlBackend::kEgl
                                                                        : GlBackend::kOsMesa;
  render.Finish();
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
