#include "models/servo/play_probe.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "sim/core/errors.h"

namespace gearsim::models {
namespace {

constexpr double kHeavier = 1e6;
constexpr int kContactSteps = 3;

}  // namespace

PlayMeasurement MeasurePlay(const GearTrainParams& params, Mesh mesh, double physics_step_s,
                            double driven_angle_rad) {
  GEARSIM_DEMAND(mesh != Mesh::kGearhead);
  const int driven = static_cast<int>(mesh) + 1;  // motor_load: the load gear; load_sensor: sensor
  const int driver = driven - 1;
  GearTrainParams p = params;
  const auto inertia = ResolveInertias(params);
  p.inertia_mode = InertiaMode::kPerWheel;
  for (int body = 1; body < 4; ++body)
    p.gear(static_cast<Body>(body)).inertia_kg_m2 = inertia[body];
  p.gear(static_cast<Body>(driven)).inertia_kg_m2 = inertia[driven] * kHeavier;
  p.rotor_friction_Nm_s_per_rad = p.load_friction_Nm_s_per_rad = 0.0;
  p.mesh(mesh).restitution = 0.0;
  // The play is the geometry's: where the flanks first touch, not how far they give.
  p.mesh(mesh).tooth_stiffness = ToothStiffness::kRigid;
  p.mesh(mesh).tooth_friction = 0.0;
  GearTrain train(p);

  const auto ratio = RatiosToLoad(params);
  const MeshSpec& spec = params.mesh(mesh);
  // delta = theta_driven - (r_driven / r_driver) theta_driver: with the driven side held, the
  // driver turns at -delta_rate r_driver / r_driven.
  const double expected_half = std::max(0.5 * spec.backlash_rad, 1e-4);
  const double delta_rate = expected_half / (kProbeSteps * physics_step_s);
  // The place on the revolution: every body at the ideal ratios to the driven wheel's angle.
  std::array<double, 4> rest{};
  for (int body = 0; body < 4; ++body) rest[body] = driven_angle_rad * ratio[body] / ratio[driven];
  PlayMeasurement result;
  for (double direction : {1.0, -1.0}) {
    for (int body = 0; body < 4; ++body) train.SetState(static_cast<Body>(body), rest[body], 0.0);
    int in_contact = 0;
    int step = 0;
    for (; step < 4 * kProbeSteps && in_contact < kContactSteps; ++step) {
      const double driver_speed = -direction * delta_rate * ratio[driver] / ratio[driven];
      for (int body = 0; body <= driver; ++body) {
        const Body b = static_cast<Body>(body);
        train.SetState(b, train.angle_rad(b), driver_speed * ratio[body] / ratio[driver]);
      }
      for (int body = driven; body < 4; ++body) {
        train.SetState(static_cast<Body>(body), rest[body], 0.0);
      }
      train.PreStep();
      train.StepPhysics(physics_step_s);
      // A stop is a flank that carries the push, not one merely within the contact band.
      const bool pushed = std::abs(train.mesh_torque_Nm(mesh)) > 1e-12;
      in_contact = pushed ? in_contact + 1 : 0;
    }
    if (in_contact < kContactSteps) {
      throw SimulationError(step * physics_step_s, std::string(kMeshNames[driven - 1]) + ".gap_rad",
                            "the play probe met no flank");
    }
    (direction > 0.0 ? result.upper_rad : result.lower_rad) = train.gap_rad(mesh);
  }
  return result;
}

}  // namespace gearsim::models
