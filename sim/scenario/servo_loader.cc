#include "sim/scenario/servo_loader.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "models/servo/servo_linear_model.h"
#include "sim/core/gear_errors.h"
#include "sim/core/gear_geometry.h"
#include "sim/core/units.h"
#include "sim/scenario/loop_model.h"
#include "sim/scenario/record_values.h"

namespace gearsim::sim {
namespace {

using models::ContactLaw;
using models::GearSpec;
using models::MeshSpec;

// A teeth mesh's compliance and flank friction (docs/model.md, "Tooth compliance"): the word
// `rigid` or `iso6336`, or the single stiffness c' as a number; refused on a lumped mesh.
void ReadToothMechanics(YamlMap& map, MeshSpec& mesh) {
  const bool words = map.Has("tooth_stiffness");
  const bool number = map.Has("tooth_stiffness_N_per_mm_um");
  if (words && number) {
    map.Fail("tooth_stiffness_N_per_mm_um",
             "give tooth_stiffness (rigid or iso6336) or tooth_stiffness_N_per_mm_um, not both");
  }
  const std::string word = map.Choice("tooth_stiffness", {"rigid", "iso6336"}, "rigid");
  mesh.tooth_stiffness =
      word == "iso6336" ? models::ToothStiffness::kIso6336 : models::ToothStiffness::kRigid;
  if (number) {
    mesh.tooth_stiffness = models::ToothStiffness::kGiven;
    mesh.tooth_single_stiffness_N_per_mm_um = map.Number(
        "tooth_stiffness_N_per_mm_um", std::nullopt, map.Range("tooth_stiffness_N_per_mm_um"));
  } else {
    map.Number("tooth_stiffness_N_per_mm_um", 0.0);  // a known key
  }
  mesh.tooth_damping_ratio =
      map.Number("tooth_damping_ratio", mesh.tooth_damping_ratio, map.Range("tooth_damping_ratio"));
  mesh.tooth_friction = map.Number("tooth_friction", 0.0, map.Range("tooth_friction"));
  if (mesh.law == ContactLaw::kTeeth) return;
  for (const char* key : {"tooth_stiffness", "tooth_stiffness_N_per_mm_um", "tooth_damping_ratio",
                          "tooth_friction"}) {
    if (map.Has(key)) {
      map.Fail(key,
               "only the teeth law has tooth flanks; this mesh has law dead_zone or elastic "
               "(their contact takes stiffness_Nm_per_rad and damping_Nm_s_per_rad)");
    }
  }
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
  const bool damper_given = map.Has("damper");
  if (map.Choice("damper", {"capped", "linear"}, "capped") == "linear") {
    mesh.damper = models::ElasticDamper::kLinear;
  }
  if (damper_given && !elastic) {
    map.Fail("damper",
             "only the elastic law has a damper law; this mesh has law dead_zone or teeth");
  }
  if (!gearhead) ReadToothMechanics(map, mesh);
  map.Finish();
  return mesh;
}

// The wheel as made (docs/model.md, "Manufacturing errors"): an ISO 1328-1 class sets the runout
// and the single pitch deviations' limit, which runout_mm and pitch_deviation_mm override.
void ReadWheelErrors(YamlMap& map, GearSpec& gear) {
  gearsim::Iso1328Tolerances limits;
  if (map.Has("accuracy_grade")) {
    gear.accuracy_grade = map.Integer("accuracy_grade", std::nullopt, map.Range("accuracy_grade"));
    limits = gearsim::Iso1328(*gear.accuracy_grade, gear.module_m, 2.0 * gear.reference_radius_m());
  } else {
    map.Integer("accuracy_grade", 0);  // known key
  }
  gear.runout_m = map.Length("runout", map.Range("runout")).value_or(limits.runout_m);
  gear.runout_phase_rad = map.Angle("runout_phase", map.Range("runout_phase")).value_or(0.0);
  gear.pitch_deviation_m =
      map.Length("pitch_deviation", map.Range("pitch_deviation")).value_or(limits.single_pitch_m);
  gear.error_seed = static_cast<std::uint64_t>(
      map.Integer("error_seed", static_cast<int>(gear.error_seed), map.Range("error_seed")));
  gear.tooth_position_m =
      gearsim::PitchPattern(gear.teeth, gear.pitch_deviation_m, gear.error_seed);
  gear.youngs_modulus_Pa =
      map.Modulus("youngs_modulus", map.Range("youngs_modulus")).value_or(gear.youngs_modulus_Pa);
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
  ReadWheelErrors(map, gear);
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
  ToothContactKeys().Read(map, t);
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
  // The key that gave a wheel its errors, as the file names it.
  auto errors_key = [](const YamlMap& map, const GearSpec& gear) {
    if (gear.accuracy_grade) return std::string("accuracy_grade");
    return map.GivenAs(gear.runout_m > 0.0 ? "runout_m" : "pitch_deviation_m");
  };
  if (!teeth && outer.has_errors()) {
    outer_map.Fail(errors_key(outer_map, outer),
                   fmt::format("only the teeth law has manufacturing errors; meshes.{} has law "
                               "dead_zone or elastic",
                               models::kMeshNames[static_cast<int>(mesh)]));
  }
  if (!motor_load && !load_in_teeth && train.load_gear.has_errors()) {
    YamlMap load_map = gears.Map("load");
    load_map.Fail(
        errors_key(load_map, train.load_gear),
        "only the teeth law has manufacturing errors, and no mesh of the load gear uses it");
  }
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

}  // namespace

models::ServoParams WithModelError(const models::ServoParams& nominal, double a_scale) {
  const models::ServoLinearModel m = models::LinearizeServo(nominal);
  models::ServoParams actual = nominal;
  actual.train.load_friction_Nm_s_per_rad += (a_scale - 1.0) * -m.a_per_s * m.j_eq_kg_m2;
  return actual;
}

namespace {

void ReadMotor(YamlMap motor, models::ServoParams& servo) {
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
}

// The sections of the external meshes, kept for the messages about them that come later.
struct MeshMaps {
  YamlMap motor_load, load_sensor;
};

// The gearhead, the wheels, the load axis and the meshes (the teeth law's play resolved).
MeshMaps ReadTrain(YamlMap& plant, models::GearTrainParams& train) {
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
  MeshMaps maps{meshes.Map("motor_load"), meshes.Map("load_sensor")};
  bool motor_load_play = false, load_sensor_play = false;
  train.motor_load = ReadMesh(maps.motor_load, &motor_load_play);
  train.load_sensor = ReadMesh(maps.load_sensor, &load_sensor_play);
  meshes.Finish();
  ReadToothContact(plant.Map("tooth_contact"), train.tooth_contact);
  ResolveToothPlay(plant, maps.motor_load, motor_load_play, models::Mesh::kMotorLoad, train);
  ResolveToothPlay(plant, maps.load_sensor, load_sensor_play, models::Mesh::kLoadSensor, train);
  // With runout the play changes along the revolution; nowhere may it close. A jam is reported
  // at the runout of the mesh's wheel with the larger one.
  for (models::Mesh mesh : {models::Mesh::kMotorLoad, models::Mesh::kLoadSensor}) {
    const bool motor_load = mesh == models::Mesh::kMotorLoad;
    const GearSpec& driver = motor_load ? train.motor_gear : train.load_gear;
    const GearSpec& driven = motor_load ? train.load_gear : train.sensor_gear;
    const bool driver_larger = driver.runout_m > driven.runout_m;
    YamlMap wheel = gears.Map(driver_larger ? (motor_load ? "motor" : "load")
                                            : (motor_load ? "load" : "sensor"));
    ValidateAt(wheel, [&] {
      try {
        models::PlayAlongRevolutionOf(train, mesh);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string("runout_m: ") + e.what());
      }
    });
  }
  return maps;
}

void ReadPotentiometer(YamlMap sensor, models::PotentiometerParams& p) {
  p.gain_V_per_rad =
      sensor.Number("gain_V_per_rad", p.gain_V_per_rad, sensor.Range("gain_V_per_rad"));
  p.adc_bits = sensor.Integer("adc_bits", p.adc_bits, sensor.Range("adc_bits"));
  p.adc_range_V = sensor.Number("adc_range_V", p.adc_range_V, sensor.Range("adc_range_V"));
  p.noise_std_V = sensor.Number("noise_std_V", p.noise_std_V, sensor.Range("noise_std_V"));
  p.seed = static_cast<std::uint64_t>(
      sensor.Integer("seed", static_cast<int>(p.seed), sensor.Range("seed")));
  ValidateAt(sensor, [&] { p.Validate(); });
  sensor.Finish();
}

// An elastic mesh stiff for its physics step: stable, but its cycles off by more than 0.1 %.
std::vector<std::string> ElasticAccuracyWarnings(const models::GearTrainParams& train,
                                                 const MeshMaps& maps, double physics_step_s) {
  std::vector<std::string> warnings;
  for (auto [mesh, map] : {std::pair{models::Mesh::kMotorLoad, &maps.motor_load},
                           std::pair{models::Mesh::kLoadSensor, &maps.load_sensor}}) {
    const double wn_dt = train.ElasticWnDt(mesh, physics_step_s);
    if (wn_dt <= models::kAccurateElasticWnDt) continue;
    const std::string key = "stiffness_Nm_per_rad";
    warnings.push_back(fmt::format(
        "{}: {}: w_n dt = {:.3g} at physics_step_s = {:g} is stable (below 1) but not accurate: "
        "a hunting period within about 0.1 % needs w_n dt <= {} (physics_step_s <= {:.2g} s, or "
        "a softer contact; docs/model.md section 4)",
        map->LocationOf(key), map->PathOf(key), wn_dt, physics_step_s, models::kAccurateElasticWnDt,
        physics_step_s * models::kAccurateElasticWnDt / wn_dt));
  }
  return warnings;
}

models::LoadKick ReadLoadKick(YamlMap kick, double duration_s) {
  models::LoadKick k;
  k.time_s = kick.Number("time_s", 0.0, FromBelow(0.0, duration_s));
  // deg/s, or rad/s (the recorded scenario's key: a record must load back bit for bit).
  if (kick.Has("speed_deg_s") && kick.Has("speed_rad_s")) {
    kick.Fail("speed_rad_s", "give either speed_deg_s or speed_rad_s, not both");
  }
  k.speed_rad_s = kick.Has("speed_rad_s")
                      ? kick.Number("speed_rad_s", std::nullopt,
                                    kick.Range("speed_deg_s").Scaled(DegToRad(1.0)))
                      : DegToRad(kick.Number("speed_deg_s", 0.0, kick.Range("speed_deg_s")));
  kick.Number("speed_rad_s", 0.0);  // known key
  kick.Finish();
  return k;
}

// The model error's scale s: the friction it adds must not be negative, and must be one the
// physics step can integrate (the range's top is then the largest scale it can, found by
// bisection; the nominal train passed its check before).
double ReadModelError(YamlMap error, const models::ServoParams& servo, double physics_step_s) {
  const double a_scale = error.Number("a_scale", 1.0, error.Range("a_scale"));
  // s >= (N k)^2 / R / (b_eq + (N k)^2 / R).
  const models::ServoLinearModel m = models::LinearizeServo(servo);
  const double electrical = std::pow(m.total_ratio * servo.motor.torque_constant_Nm_per_A, 2) /
                            servo.motor.resistance_ohm;
  const double lowest = electrical / (m.b_eq_Nm_s_per_rad + electrical);
  error.Require(a_scale >= lowest && a_scale <= 100.0, "a_scale",
                fmt::format("in [{:.6g}, 100] (below, the friction it stands for would be "
                            "negative)",
                            lowest),
                a_scale);
  auto integrable = [&](double scale) {
    try {
      WithModelError(servo, scale).train.Validate(physics_step_s);
      return true;
    } catch (const std::invalid_argument&) {
      return false;
    }
  };
  if (!integrable(a_scale)) {
    double ok = std::min(1.0, lowest), bad = a_scale;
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
                           lowest, ok, physics_step_s, a_scale));
  }
  error.Finish();
  return a_scale;
}

}  // namespace

ServoReading ReadServo(YamlMap plant, const TimeConfig& time) {
  ServoReading reading;
  models::ServoParams& servo = reading.nominal;
  ReadMotor(plant.Map("motor"), servo);
  const MeshMaps meshes = ReadTrain(plant, servo.train);
  ReadPotentiometer(plant.Map("sensor"), servo.sensor);
  YamlMap amplifier = plant.Map("amplifier");
  servo.amplifier_limit_V =
      amplifier.Number("limit_V", servo.amplifier_limit_V, amplifier.Range("limit_V"));
  amplifier.Finish();
  ValidateAt(plant, [&] { servo.train.Validate(time.physics_step_s); });
  reading.warnings = ElasticAccuracyWarnings(servo.train, meshes, time.physics_step_s);
  servo.load_kick = ReadLoadKick(plant.Map("load_kick"), time.duration_s);
  reading.a_scale = ReadModelError(plant.Map("model_error"), servo, time.physics_step_s);
  plant.Finish();
  return reading;
}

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
  // The capped damper records as before the key existed.
  if (mesh.damper == models::ElasticDamper::kLinear) m["damper"] = "linear";
  // Rigid teeth without friction record as before the keys existed.
  if (mesh.tooth_stiffness == models::ToothStiffness::kIso6336) m["tooth_stiffness"] = "iso6336";
  if (mesh.tooth_stiffness == models::ToothStiffness::kGiven) {
    m["tooth_stiffness_N_per_mm_um"] = Number(mesh.tooth_single_stiffness_N_per_mm_um);
  }
  if (mesh.compliant()) m["tooth_damping_ratio"] = Number(mesh.tooth_damping_ratio);
  if (mesh.tooth_friction != 0.0) m["tooth_friction"] = Number(mesh.tooth_friction);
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
  // A wheel without errors is recorded as before they existed (its input hash unchanged).
  if (gear.accuracy_grade) g["accuracy_grade"] = *gear.accuracy_grade;
  if (gear.has_errors()) {
    g["runout_m"] = Number(gear.runout_m);
    g["runout_phase_rad"] = Number(gear.runout_phase_rad);
    g["pitch_deviation_m"] = Number(gear.pitch_deviation_m);
    g["error_seed"] = gear.error_seed;
  }
  if (gear.youngs_modulus_Pa != gearsim::kIso6336SteelModulus_Pa) {
    g["youngs_modulus_Pa"] = Number(gear.youngs_modulus_Pa);
  }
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
  if (s.train.has_tooth_contact())
    p["tooth_contact"] = ToothContactKeys().Record(s.train.tooth_contact);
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

}  // namespace

const BoundSection<models::ToothContactSettings>& ToothContactKeys() {
  using S = models::ToothContactSettings;
  static const BoundSection<S> keys(
      "plant.servo", "plant.tooth_contact",
      {NumberKey<S>("world_scale", &S::world_scale, "-", Closed(1, 1e4),
                    "every length is this many times larger inside Bullet (its collision "
                    "tolerances are made for metre-sized bodies); angles, inertias and torques are "
                    "unchanged"),
       LengthKey<S>("margin", &S::margin_m, AboveUpTo(0, 0.01),
                    "collision margin (real size); each tooth's core is inset by it and Bullet "
                    "adds it back (the flanks stay exact, the corners are rounded by it)",
                    ", and at most a hundredth of the module"),
       NumberKey<S>("erp", &S::erp, "-", Closed(0, 1),
                    "Bullet's contact ERP: the share of a penetration pushed out per step"),
       LengthKey<S>("contact_band", &S::contact_band_m, AboveUpTo(0, 0.1),
                    "flanks this close count as touching, for the contact state, the impacts and "
                    "`tooth_pairs` (rigid polygonal teeth rattle by about a micrometre on their "
                    "chords at speed; the band keeps that from reading as leaving the flank); at "
                    "least the hulls' own accuracy",
                    ", and at most a tenth of the module"),
       IntegerKey<S>("solver_iterations", &S::solver_iterations, Closed(1, 1000),
                     "iterations of Bullet's sequential-impulse solver for the contacts"),
       NumberKey<S>(
           "speculation_reach", &S::speculation_reach, "steps", Closed(1, 1000),
           "how far ahead a tooth pair's contact is solved before it touches: pairs "
           "within `contact_band + speculation_reach |gap speed| r_tip physics_step_s` of "
           "each other get a speculative row (docs/model.md, \"Tooth contact\"); 1 is what "
           "one step can close, more a margin for an approach that speeds up within the "
           "step, at the cost of rows that cannot act")});
  return keys;
}

YAML::Node RecordServoSection(const ScenarioConfig& config) {
  return ServoSection(config.servo_nominal(), config.servo_a_scale());
}

ControllerContext ReadServoSection(YamlMap& plant, const models::Disturbance& disturbance,
                                   ScenarioConfig& config) {
  const ServoReading servo = ReadServo(plant, config.time);
  config.warnings = servo.warnings;
  config.servo_nominal() = servo.nominal;
  config.servo() = WithModelError(servo.nominal, servo.a_scale);
  config.servo_a_scale() = servo.a_scale;
  config.servo().disturbance = disturbance;
  config.servo().train.step_scheme = config.time.step_scheme;
  config.servo().train.merge_rigid_ratios = config.time.merge_rigid_ratios;
  return {-config.servo().amplifier_limit_V, config.servo().amplifier_limit_V,
          ServoLoopModel(servo.nominal), config.time.control_period_s};
}

}  // namespace gearsim::sim
