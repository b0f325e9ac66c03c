#include "sim/analysis/tooth_mesh_analysis.h"

#include <algorithm>
#include <cmath>

#include "models/servo/tooth_compliance.h"

namespace gearsim::sim {
namespace {

LoadedToothMesh AnalyzeLoaded(const models::ServoParams& servo, models::Mesh mesh,
                              double physics_step_s) {
  const models::GearTrainParams& train = servo.train;
  LoadedToothMesh l;
  l.torque_Nm = ProbeTorqueAtLoad(servo);
  l.physics_step_s = physics_step_s;
  const models::LoadedMesh probe =
      models::MeasureLoadedMesh(train, mesh, l.torque_Nm, physics_step_s);
  if (const auto c = models::ComplianceOf(train, mesh)) {
    l.compliance = c;
    l.measured_mesh_stiffness_N_per_mm_um =
        probe.measured_stiffness_N_per_m() / (kNPerMmUm_in_Pa * c->face_width_m);
  }
  l.loaded_te_pp_m = probe.te_peak_to_peak_m;
  l.mesh_efficiency = probe.efficiency;
  const models::Body driver =
      mesh == models::Mesh::kMotorLoad ? models::Body::kMotorGear : models::Body::kLoadGear;
  const models::Body driven =
      mesh == models::Mesh::kMotorLoad ? models::Body::kLoadGear : models::Body::kSensorGear;
  l.mesh_efficiency_formula =
      1.0 - train.mesh(mesh).tooth_friction *
                OhlendorfLossFactor(models::MeshGeometryOf(train, mesh), train.gear(driver).teeth,
                                    train.gear(driven).teeth);
  l.samples = probe.samples;
  return l;
}

}  // namespace

double ProbeTorqueAtLoad(const models::ServoParams& servo) {
  const double at_motor_gear = servo.motor.torque_constant_Nm_per_A * servo.amplifier_limit_V /
                               servo.motor.resistance_ohm * servo.train.gearhead_ratio;
  return at_motor_gear * servo.train.load_gear.teeth / servo.train.motor_gear.teeth;
}

std::vector<ToothMeshAnalysis> AnalyzeToothMeshes(const models::ServoParams& servo,
                                                  double physics_step_s) {
  const models::GearTrainParams& train = servo.train;
  std::vector<ToothMeshAnalysis> meshes;
  for (models::Mesh mesh : {models::Mesh::kMotorLoad, models::Mesh::kLoadSensor}) {
    const models::MeshSpec& spec = train.mesh(mesh);
    if (spec.law != models::ContactLaw::kTeeth) continue;
    const MeshGeometry g = models::MeshGeometryOf(train, mesh);
    ToothMeshAnalysis t;
    t.mesh = models::kMeshNames[static_cast<int>(mesh)];
    t.contact_ratio = g.contact_ratio;
    t.play_rad = t.play_min_rad = t.play_max_rad = g.play_at_driven_rad;
    t.along = models::PlayAlongRevolutionOf(train, mesh);
    if (!t.along.empty()) t.play_min_rad = t.play_max_rad = t.along.front().play_rad;
    for (const PlayAtAngle& p : t.along) {
      t.play_min_rad = std::min(t.play_min_rad, p.play_rad);
      t.play_max_rad = std::max(t.play_max_rad, p.play_rad);
    }
    if (spec.compliant() || spec.tooth_friction > 0.0) {
      t.loaded = AnalyzeLoaded(servo, mesh, physics_step_s);
    }
    meshes.push_back(t);
  }
  return meshes;
}

}  // namespace gearsim::sim
