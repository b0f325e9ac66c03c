#include "models/servo/mesh_load_probe.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "models/servo/tooth_compliance.h"
#include "sim/core/errors.h"

namespace gearsim::models {
namespace {

constexpr double kHeavier = 1e6;
constexpr double kOpenPlay_rad = 10.0 * std::numbers::pi / 180.0;
// Settled: the contact holds the load gear's torque to 1e-3 for this many steps in a row.
constexpr int kSettledSteps = 50;
constexpr int kMaxSettleSteps = 50 * kLoadSettleSteps;

// What one roll gives, step by step.
struct Roll {
  std::vector<double> gap_rad;
  std::vector<int> pairs;
  double driver_energy_J = 0.0, driven_energy_J = 0.0;
};

constexpr int Held(Mesh mesh) {
  return mesh == Mesh::kMotorLoad ? static_cast<int>(Body::kMotorGear)
                                  : static_cast<int>(Body::kSensorGear);
}

GearTrainParams ProbeParams(const GearTrainParams& params, Mesh mesh, bool rigid) {
  GearTrainParams p = params;
  const auto inertia = ResolveInertias(params);
  p.inertia_mode = InertiaMode::kPerWheel;
  for (int body = 1; body < 4; ++body) {
    p.gear(static_cast<Body>(body)).inertia_kg_m2 = inertia[body];
  }
  const Body held = static_cast<Body>(Held(mesh));
  p.gear(held).inertia_kg_m2 = inertia[Held(mesh)] * kHeavier;
  p.rotor_friction_Nm_s_per_rad = p.load_friction_Nm_s_per_rad = 0.0;
  MeshSpec& other = p.mesh(mesh == Mesh::kMotorLoad ? Mesh::kLoadSensor : Mesh::kMotorLoad);
  if (other.law == ContactLaw::kTeeth || other.backlash_rad > 0.0) {
    other = MeshSpec{};
    other.backlash_rad = kOpenPlay_rad;  // a dead zone the probe never crosses
  }
  if (rigid) {
    p.mesh(mesh).tooth_stiffness = ToothStiffness::kRigid;
    p.mesh(mesh).tooth_friction = 0.0;
  }
  return p;
}

Roll RollThrough(const GearTrainParams& params, Mesh mesh, double torque_Nm, double dt_s,
                 const LoadRollSteps& steps, bool rigid) {
  GearTrain train(ProbeParams(params, mesh, rigid));
  const auto ratio = RatiosToLoad(params);
  const int load = static_cast<int>(Body::kLoadGear), held = Held(mesh);
  const int driver = static_cast<int>(mesh), driven = driver + 1;
  // The load gear brakes against the motor gear's push, or pushes the sensor gear.
  const double load_torque = mesh == Mesh::kMotorLoad ? -torque_Nm : torque_Nm;
  train.SetLoadTorque(load_torque);
  const double pitch = 2.0 * std::numbers::pi / params.gear(static_cast<Body>(driven)).teeth;
  const double held_speed = ratio[held] / ratio[driven] * pitch / (steps.roll * dt_s);
  // The held wheel turns as it is set; an opened mesh's wheels ride at the ideal ratio to the
  // load gear (setting the motor gear sets the rotor riding on its link).
  const Mesh other = mesh == Mesh::kMotorLoad ? Mesh::kLoadSensor : Mesh::kMotorLoad;
  const bool opened = train.params().mesh(other).backlash_rad == kOpenPlay_rad;
  const Body carried = mesh == Mesh::kMotorLoad ? Body::kSensorGear : Body::kMotorGear;
  auto carry = [&](double held_angle, double speed) {
    train.SetState(static_cast<Body>(held), held_angle, speed);
    if (!opened) return;
    const double k = ratio[static_cast<int>(carried)] / ratio[load];
    train.SetState(carried, k * train.angle_rad(Body::kLoadGear),
                   k * train.speed_rad_s(Body::kLoadGear));
  };
  // At rest: the load gear turns by less than this per step. Compliant teeth held still keep
  // chattering by about 1e-8 rad a step where a pair's manifold points trade its stiffness (seen
  // on polyamide wheels at 8 us), so for them it is 1e-4 of the static deflection more.
  const auto compliance = rigid ? std::nullopt : ComplianceOf(params, mesh);
  const double r_b2 = params.gear(static_cast<Body>(driven)).base_radius_m();
  const double still_rad =
      1e-9 + (compliance ? 1e-4 * torque_Nm / (compliance->mesh_N_per_m * r_b2 * r_b2) : 0.0);
  int settled = 0, step = 0;
  for (; settled < kSettledSteps; ++step) {
    if (step == kMaxSettleSteps) {
      throw SimulationError(step * dt_s, std::string(kMeshNames[driver]) + ".gap_rad",
                            "the load probe did not settle against the flank");
    }
    carry(0.0, 0.0);
    train.PreStep();
    train.StepPhysics(dt_s);
    const double on_load =
        mesh == Mesh::kMotorLoad ? train.mesh_torque_Nm(mesh) : train.driver_torque_Nm(mesh);
    const bool holds = std::abs(on_load + load_torque) <= 1e-3 * torque_Nm &&
                       std::abs(train.speed_rad_s(Body::kLoadGear)) * dt_s < still_rad;
    settled = holds ? settled + 1 : 0;
  }
  Roll roll;
  double held_angle = 0.0;
  const Body a = static_cast<Body>(driver), b = static_cast<Body>(driven);
  for (int k = -steps.settle; k < steps.roll; ++k) {
    carry(held_angle, held_speed);
    const double driver_before = train.speed_rad_s(a), driven_before = train.speed_rad_s(b);
    train.PreStep();
    train.StepPhysics(dt_s);
    held_angle += held_speed * dt_s;
    if (k < 0) continue;  // the start of the roll, until the load gear rolls with it
    roll.gap_rad.push_back(train.gap_rad(mesh));
    roll.pairs.push_back(train.tooth_pairs_in_contact(mesh));
    // A torque held over the step does the work torque * dt * (w_before + w_after) / 2 (the
    // kinetic energy it adds); the speed after the step alone would count a ringing wheel's
    // 0.5 J dw^2 per step as power through the mesh.
    roll.driver_energy_J +=
        train.driver_torque_Nm(mesh) * 0.5 * (driver_before + train.speed_rad_s(a)) * dt_s;
    roll.driven_energy_J +=
        train.mesh_torque_Nm(mesh) * 0.5 * (driven_before + train.speed_rad_s(b)) * dt_s;
  }
  return roll;
}

}  // namespace

LoadRollSteps LoadRollStepsOf(const GearTrainParams& params, Mesh mesh, double physics_step_s) {
  const auto compliance = ComplianceOf(params, mesh);
  const double roll_s = compliance ? kLoadRollModePeriods / compliance->natural_frequency_Hz : 0.0;
  // Whole multiples of the sampling stride, the settling a quarter of the roll as at the fewest.
  const int strides = std::max(kLoadRollSteps / kLoadSamples,
                               static_cast<int>(std::ceil(roll_s / physics_step_s / kLoadSamples)));
  const int roll = strides * kLoadSamples;
  return {roll * kLoadSettleSteps / kLoadRollSteps, roll};
}

LoadedMesh MeasureLoadedMesh(const GearTrainParams& params, Mesh mesh, double torque_Nm,
                             double physics_step_s) {
  GEARSIM_DEMAND(mesh != Mesh::kGearhead && params.mesh(mesh).law == ContactLaw::kTeeth);
  GEARSIM_DEMAND(torque_Nm > 0.0);
  const LoadRollSteps steps = LoadRollStepsOf(params, mesh, physics_step_s);
  const Roll loaded = RollThrough(params, mesh, torque_Nm, physics_step_s, steps, false);
  const Roll reference = RollThrough(params, mesh, torque_Nm, physics_step_s, steps, true);
  const int driven = static_cast<int>(mesh) + 1;
  const double r_b2 = params.gear(static_cast<Body>(driven)).base_radius_m();
  LoadedMesh out;
  out.torque_Nm = torque_Nm;
  out.force_N = torque_Nm / params.load_gear.base_radius_m();
  const double pitch = 2.0 * std::numbers::pi / params.gear(static_cast<Body>(driven)).teeth;
  double lowest = 0.0, highest = 0.0, sum = 0.0;
  for (int k = 0; k < steps.roll; ++k) {
    // The driver pushes the driven wheel: the gap sits at its lower flank, lower under load.
    const double deflection = (reference.gap_rad[k] - loaded.gap_rad[k]) * r_b2;
    sum += deflection;
    lowest = k == 0 ? deflection : std::min(lowest, deflection);
    highest = k == 0 ? deflection : std::max(highest, deflection);
    if (k % (steps.roll / kLoadSamples) == 0) {
      out.samples.push_back({pitch * (k + 1) / steps.roll, deflection, loaded.pairs[k]});
    }
  }
  out.mean_deflection_m = sum / steps.roll;
  out.te_peak_to_peak_m = highest - lowest;
  out.efficiency = -loaded.driven_energy_J / loaded.driver_energy_J;
  return out;
}

}  // namespace gearsim::models
