#include "models/servo/gear_train_params.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "models/servo/gear_train_indices.h"
#include "sim/core/errors.h"
#include "sim/core/units.h"

namespace gearsim::models {
namespace {

using namespace train_indices;

void ValidateGear(const char* name, const GearSpec& g) {
  g.Validate(name);
  if (!(g.mass_kg > 0.0))
    throw std::invalid_argument(fmt::format("{}.mass_kg: must be > 0, got {}", name, g.mass_kg));
  if (g.inertia_kg_m2 && !(*g.inertia_kg_m2 > 0.0)) {
    throw std::invalid_argument(
        fmt::format("{}.inertia_kg_m2: must be > 0, got {}", name, *g.inertia_kg_m2));
  }
  if (!(g.youngs_modulus_Pa >= 1e8 && g.youngs_modulus_Pa <= 1e12)) {
    throw std::invalid_argument(
        fmt::format("{}.youngs_modulus_Pa: must be in [0.1, 1000] GPa, got {:g} GPa", name,
                    g.youngs_modulus_Pa * 1e-9));
  }
}

// A compliant mesh's impacts follow from its stiffness and damping: a restitution on top would
// be a second, invented law of the same impact.
void ValidateToothMechanics(const MeshSpec& s, const std::string& name) {
  if (s.law != ContactLaw::kTeeth) return;
  auto require = [&](bool ok, const std::string& message) {
    if (!ok) throw std::invalid_argument(name + "." + message);
  };
  require(s.tooth_friction >= 0.0 && s.tooth_friction <= 1.0,
          fmt::format("tooth_friction: must be in [0, 1], got {:g}", s.tooth_friction));
  if (!s.compliant()) return;
  require(
      s.tooth_stiffness != ToothStiffness::kGiven || (s.tooth_single_stiffness_N_per_mm_um > 0.0 &&
                                                      s.tooth_single_stiffness_N_per_mm_um <= 1e3),
      fmt::format("tooth_stiffness_N_per_mm_um: must be in (0, 1000], got {:g}",
                  s.tooth_single_stiffness_N_per_mm_um));
  require(s.tooth_damping_ratio >= 0.0 && s.tooth_damping_ratio <= 1.0,
          fmt::format("tooth_damping_ratio: must be in [0, 1], got {:g}", s.tooth_damping_ratio));
  require(s.restitution == 0.0,
          fmt::format("restitution: must be 0 for compliant teeth, whose impacts follow from their "
                      "stiffness and tooth_damping_ratio; got {:g}",
                      s.restitution));
}

void ValidateToothContact(const GearTrainParams& p) {
  if (p.gearhead.law == ContactLaw::kTeeth) {
    throw std::invalid_argument(
        "gearhead.law: the gearhead is inside the motor and has no teeth here; expected dead_zone "
        "or elastic");
  }
  if (!p.has_tooth_contact()) return;
  if (p.gearhead.backlash_rad != 0.0) {
    throw std::invalid_argument(fmt::format(
        "gearhead.backlash: must be 0 with a teeth mesh, got {:g} deg: the rotor then rides on "
        "the motor gear's link (a light motor gear between the rotor and a tooth contact would "
        "make Bullet's iterative contact solver converge very slowly)",
        RadToDeg(p.gearhead.backlash_rad)));
  }
  for (Mesh mesh : {Mesh::kMotorLoad, Mesh::kLoadSensor}) {
    if (p.mesh(mesh).law == ContactLaw::kTeeth) MeshGeometryOf(p, mesh);  // throws
    ValidateToothMechanics(p.mesh(mesh), std::string("meshes.") + kMeshNames[Index(mesh)]);
  }
  const ToothContactSettings& t = p.tooth_contact;
  const double module =
      std::min({p.motor_gear.module_m, p.load_gear.module_m, p.sensor_gear.module_m});
  auto require = [](bool ok, const std::string& message) {
    if (!ok) throw std::invalid_argument("tooth_contact." + message);
  };
  require(t.world_scale >= 1.0 && t.world_scale <= 1e4,
          fmt::format("world_scale: must be in [1, 1e4], got {:g}", t.world_scale));
  require(t.margin_m > 0.0 && t.margin_m <= 0.01 * module,
          fmt::format("margin_m: must be in (0, {:g}] mm (a hundredth of the module), got {:g} mm",
                      MToMm(0.01 * module), MToMm(t.margin_m)));
  require(t.erp >= 0.0 && t.erp <= 1.0, fmt::format("erp: must be in [0, 1], got {:g}", t.erp));
  require(
      t.contact_band_m > 0.0 && t.contact_band_m <= 0.1 * module,
      fmt::format("contact_band_m: must be in (0, {:g}] mm (a tenth of the module), got {:g} mm",
                  MToMm(0.1 * module), MToMm(t.contact_band_m)));
  require(t.solver_iterations >= 1 && t.solver_iterations <= 1000,
          fmt::format("solver_iterations: must be in [1, 1000], got {}", t.solver_iterations));
}

}  // namespace

const MeshSpec& GearTrainParams::mesh(Mesh m) const {
  return m == Mesh::kMotorLoad ? motor_load : m == Mesh::kLoadSensor ? load_sensor : gearhead;
}
MeshSpec& GearTrainParams::mesh(Mesh m) {
  return const_cast<MeshSpec&>(std::as_const(*this).mesh(m));
}
const GearSpec& GearTrainParams::gear(Body wheel) const {
  GEARSIM_DEMAND(wheel != Body::kRotor);
  return wheel == Body::kMotorGear  ? motor_gear
         : wheel == Body::kLoadGear ? load_gear
                                    : sensor_gear;
}
GearSpec& GearTrainParams::gear(Body wheel) {
  return const_cast<GearSpec&>(std::as_const(*this).gear(wheel));
}

double GearSpec::inertia() const {
  if (inertia_kg_m2) return *inertia_kg_m2;
  const double r = pitch_radius_m();
  return 0.5 * mass_kg * r * r;
}

std::array<double, 4> RatiosToLoad(const GearTrainParams& p) {
  const double motor_gear = static_cast<double>(p.load_gear.teeth) / p.motor_gear.teeth;
  const double sensor_gear = static_cast<double>(p.load_gear.teeth) / p.sensor_gear.teeth;
  return {p.gearhead_ratio * motor_gear, motor_gear, 1.0, sensor_gear};
}

std::array<double, 4> PhysicalSense() { return {-1.0, -1.0, 1.0, -1.0}; }

bool GearTrainParams::has_tooth_contact() const {
  return motor_load.law == ContactLaw::kTeeth || load_sensor.law == ContactLaw::kTeeth;
}

MeshGeometry MeshGeometryOf(const GearTrainParams& p, Mesh mesh) {
  GEARSIM_DEMAND(mesh != Mesh::kGearhead);
  const bool motor_load = mesh == Mesh::kMotorLoad;
  return MeshOf(motor_load ? p.motor_gear : p.load_gear, motor_load ? p.load_gear : p.sensor_gear,
                p.mesh(mesh).centre_distance_error_m,
                std::string("meshes.") + kMeshNames[Index(mesh)]);
}

namespace {

// The play of a teeth mesh whose wheels have errors at these turns of its driven wheel; empty for
// a lumped mesh or perfect wheels.
std::vector<PlayAtAngle> PlayOfErroneousMesh(const GearTrainParams& p, Mesh mesh,
                                             const std::vector<double>& driven_angles_rad) {
  GEARSIM_DEMAND(mesh != Mesh::kGearhead);
  const bool motor_load = mesh == Mesh::kMotorLoad;
  const GearSpec& driver = motor_load ? p.motor_gear : p.load_gear;
  const GearSpec& driven = motor_load ? p.load_gear : p.sensor_gear;
  if (p.mesh(mesh).law != ContactLaw::kTeeth || (!driver.has_errors() && !driven.has_errors()))
    return {};
  const TrainLayout layout = LayoutOf(p);
  const int first =
      motor_load ? static_cast<int>(Body::kMotorGear) : static_cast<int>(Body::kLoadGear);
  return PlayAtDrivenAngles(driver, driven, p.mesh(mesh).centre_distance_error_m,
                            layout.phase_rad[first], layout.phase_rad[first + 1], driven_angles_rad,
                            std::string("meshes.") + kMeshNames[Index(mesh)]);
}

}  // namespace

std::vector<PlayAtAngle> PlayAlongRevolutionOf(const GearTrainParams& p, Mesh mesh) {
  std::vector<double> angles;
  for (int i = 0; i < kPlaySamplesPerRevolution; ++i)
    angles.push_back(2.0 * kPi * i / kPlaySamplesPerRevolution);
  return PlayOfErroneousMesh(p, mesh, angles);
}

std::optional<PlayAtAngle> PlayAtLoadAngleOf(const GearTrainParams& p, Mesh mesh,
                                             double load_angle_rad) {
  const int driven = Index(kMeshEnds[Index(mesh)].driven);
  const double turn = PhysicalSense()[driven] * RatiosToLoad(p)[driven] * load_angle_rad;
  const std::vector<PlayAtAngle> at = PlayOfErroneousMesh(p, mesh, {turn});
  if (at.empty()) return std::nullopt;
  return at.front();
}

TrainLayout LayoutOf(const GearTrainParams& p) {
  // A lumped mesh stands at the reference centre distance r_1 + r_2, a tooth mesh at a_0 + error.
  auto distance = [&](Mesh mesh, const GearSpec& a, const GearSpec& b) {
    const MeshSpec& spec = p.mesh(mesh);
    return spec.law == ContactLaw::kTeeth ? MeshGeometryOf(p, mesh).centre_distance_m
                                          : a.reference_radius_m() + b.reference_radius_m();
  };
  TrainLayout layout;
  const double x_motor = -distance(Mesh::kMotorLoad, p.motor_gear, p.load_gear);
  const double x_sensor = distance(Mesh::kLoadSensor, p.load_gear, p.sensor_gear);
  layout.centre_m = {{{x_motor, 0.0}, {x_motor, 0.0}, {0.0, 0.0}, {x_sensor, 0.0}}};
  // The load gear's tooth 0 points at the sensor gear (+x), which must show it the middle of a
  // space: its tooth 0 sits half a pitch from the line of centres. Towards the motor gear (-x)
  // the load gear is turned by w = pi - (the nearest tooth centre); turning the load by w would
  // put a tooth on the line, facing a space of the motor gear; undoing it turns the motor gear
  // by w z_l / z_m the other way (external mesh).
  const double pitch_load = 2.0 * kPi / p.load_gear.teeth;
  const double w = kPi - pitch_load * std::round(kPi / pitch_load);
  const double motor_phase = kPi / p.motor_gear.teeth + w * p.load_gear.teeth / p.motor_gear.teeth;
  layout.phase_rad = {motor_phase, motor_phase, 0.0, kPi - kPi / p.sensor_gear.teeth};
  return layout;
}

std::array<double, 4> ResolveInertias(const GearTrainParams& p) {
  const auto ratio = RatiosToLoad(p);
  std::array<double, 4> j = {p.rotor_inertia_kg_m2, p.motor_gear.inertia(), p.load_gear.inertia(),
                             p.sensor_gear.inertia()};
  if (p.inertia_mode == InertiaMode::kReflectedTotal) {
    const double others = j[1] * ratio[1] * ratio[1] + j[3] * ratio[3] * ratio[3];
    j[2] = p.load_axis_inertia_kg_m2 - others;
  }
  return j;
}

double ReflectedInertiaAtLoad(const GearTrainParams& p) {
  const auto j = ResolveInertias(p);
  const auto r = RatiosToLoad(p);
  double sum = 0.0;
  for (int i = 0; i < kBodies; ++i) sum += j[i] * r[i] * r[i];
  return sum;  // = InertiasAcrossMotorLoad's two sides
}

SidesOfMotorLoad InertiasAcrossMotorLoad(const GearTrainParams& p) {
  const auto j = ResolveInertias(p);
  const auto r = RatiosToLoad(p);
  SidesOfMotorLoad s;
  for (int i = 0; i < kBodies; ++i) {
    (i <= static_cast<int>(Body::kMotorGear) ? s.driver_kg_m2 : s.driven_kg_m2) +=
        j[i] * r[i] * r[i];
  }
  return s;
}

double ReflectedFrictionAtLoad(const GearTrainParams& p) {
  const double n = RatiosToLoad(p)[0];
  return p.rotor_friction_Nm_s_per_rad * n * n + p.load_friction_Nm_s_per_rad;
}

double GearTrainParams::ReducedInertia(Mesh which) const {
  const auto j = ResolveInertias(*this);
  const auto ratio = RatiosToLoad(*this);
  const int m = Index(which);
  const int a = Index(kMeshEnds[m].driver);
  const int b = Index(kMeshEnds[m].driven);
  auto reflected = [&](int body) { return j[body] * std::pow(ratio[body] / ratio[b], 2); };
  double j_driver = 0.0, j_driven = 0.0;
  for (int i = a; i >= 0; --i) {
    j_driver += reflected(i);
    if (i == 0 || mesh(static_cast<Mesh>(i - 1)).backlash_rad > 0.0) break;
  }
  for (int i = b; i < kBodies; ++i) {
    j_driven += reflected(i);
    if (i == kBodies - 1 || mesh(static_cast<Mesh>(i)).backlash_rad > 0.0) break;
  }
  return j_driver * j_driven / (j_driver + j_driven);
}

double GearTrainParams::ElasticWnDt(Mesh which, double physics_step_s) const {
  const MeshSpec& s = mesh(which);
  if (s.law != ContactLaw::kElastic || s.backlash_rad == 0.0) return 0.0;
  return std::sqrt(s.stiffness_Nm_per_rad / ReducedInertia(which)) * physics_step_s;
}

namespace {

// Each mesh's play and restitution, and an elastic contact stiff enough to hold but not so
// stiff that the explicit contact goes unstable at the physics step.
void ValidateMeshes(const GearTrainParams& p, double physics_step_s) {
  for (int m = 0; m < kMeshes; ++m) {
    const MeshSpec& s = p.mesh(static_cast<Mesh>(m));
    // Named as in the scenario file, so the loader can point at the key.
    const std::string name =
        m == 0 ? std::string("gearhead") : std::string("meshes.") + kMeshNames[m];
    if (!(s.backlash_rad >= 0.0)) {
      throw std::invalid_argument(
          fmt::format("{}.backlash: must be >= 0, got {}", name, s.backlash_rad));
    }
    if (!(s.restitution >= 0.0 && s.restitution <= 1.0)) {
      throw std::invalid_argument(
          fmt::format("{}.restitution: must be in [0, 1], got {}", name, s.restitution));
    }
    if (s.law != ContactLaw::kElastic || s.backlash_rad == 0.0) continue;
    if (!(s.stiffness_Nm_per_rad > 0.0)) {
      throw std::invalid_argument(
          fmt::format("{}.stiffness_Nm_per_rad: must be > 0 for the elastic law, got {}", name,
                      s.stiffness_Nm_per_rad));
    }
    if (!(s.damping_Nm_s_per_rad >= 0.0)) {
      throw std::invalid_argument(fmt::format("{}.damping_Nm_s_per_rad: must be >= 0, got {}", name,
                                              s.damping_Nm_s_per_rad));
    }
    const double j_reduced = p.ReducedInertia(static_cast<Mesh>(m));
    const double wn_dt = p.ElasticWnDt(static_cast<Mesh>(m), physics_step_s);
    const double damping_dt = s.damping_Nm_s_per_rad / j_reduced * physics_step_s;
    if (wn_dt > kMaxElasticStepProduct || damping_dt > kMaxElasticStepProduct) {
      const double k_max = j_reduced * std::pow(kMaxElasticStepProduct / physics_step_s, 2);
      const double d_max = j_reduced * kMaxElasticStepProduct / physics_step_s;
      throw std::invalid_argument(fmt::format(
          "{}.stiffness_Nm_per_rad: too stiff for physics_step_s = {:g} (the explicit contact "
          "would go unstable); expected stiffness <= {:.4g} and damping <= {:.4g}, got {:g} and "
          "{:g}",
          name, physics_step_s, k_max, d_max, s.stiffness_Nm_per_rad, s.damping_Nm_s_per_rad));
    }
  }
}

// The viscous friction torques are applied explicitly too: with b dt / J above 1 (J: every
// body rigidly joined to the one braked, reflected to its axis) a step overshoots and grows.
void ValidateFriction(const GearTrainParams& p, const std::array<double, 4>& j,
                      double physics_step_s) {
  const auto ratio = RatiosToLoad(p);
  const std::array<std::pair<int, double>, 2> braked = {
      {{Index(Body::kRotor), p.rotor_friction_Nm_s_per_rad},
       {Index(Body::kLoadGear), p.load_friction_Nm_s_per_rad}}};
  for (const auto& brake : braked) {
    const int body = brake.first;  // not a structured binding: clang 14 cannot capture one
    const double friction = brake.second;
    double j_group = j[body];
    auto add = [&](int i) { j_group += j[i] * std::pow(ratio[i] / ratio[body], 2); };
    for (int i = body - 1; i >= 0 && p.mesh(static_cast<Mesh>(i)).backlash_rad == 0.0; --i) {
      add(i);
    }
    for (int i = body + 1; i < kBodies && p.mesh(static_cast<Mesh>(i - 1)).backlash_rad == 0.0;
         ++i) {
      add(i);
    }
    if (friction * physics_step_s / j_group > kMaxElasticStepProduct) {
      throw std::invalid_argument(fmt::format(
          "{}: too much friction for physics_step_s = {:g} (the explicit friction torque would "
          "go unstable on {:.4g} kg m^2); expected <= {:.4g}, got {:g}",
          body == Index(Body::kRotor) ? "motor.friction_Nm_s_per_rad"
                                      : "load_friction_Nm_s_per_rad",
          physics_step_s, j_group, kMaxElasticStepProduct * j_group / physics_step_s, friction));
    }
  }
}

}  // namespace

void GearTrainParams::Validate(double physics_step_s) const {
  if (!(rotor_inertia_kg_m2 > 0.0)) {
    throw std::invalid_argument(
        fmt::format("rotor_inertia_kg_m2: must be > 0, got {}", rotor_inertia_kg_m2));
  }
  if (!(gearhead_ratio > 0.0)) {
    throw std::invalid_argument(fmt::format("gearhead.ratio: must be > 0, got {}", gearhead_ratio));
  }
  ValidateGear("gears.motor", motor_gear);
  ValidateGear("gears.load", load_gear);
  ValidateGear("gears.sensor", sensor_gear);
  const auto j = ResolveInertias(*this);
  if (inertia_mode == InertiaMode::kReflectedTotal && !(j[2] > 0.0)) {
    throw std::invalid_argument(fmt::format(
        "load_inertia_kg_m2: must exceed the motor and sensor gears reflected to the load axis "
        "({:.4g} kg m^2), got {:.4g}; make those wheels lighter or use inertia_mode: per_wheel",
        load_axis_inertia_kg_m2 - j[2], load_axis_inertia_kg_m2));
  }
  ValidateToothContact(*this);
  ValidateMeshes(*this, physics_step_s);
  ValidateFriction(*this, j, physics_step_s);
  if (solver_iterations < 1) {
    throw std::invalid_argument(
        fmt::format("solver_iterations: must be >= 1, got {}", solver_iterations));
  }
}

}  // namespace gearsim::models
