#pragma once
// What `gearsim analyze` says of each teeth-law mesh (docs/model.md, "Tooth compliance" and
// "Manufacturing errors"): its geometry and play along the revolution, and for compliant teeth or
// friction on the flanks the loaded-mesh probe's stiffness, static transmission error and
// efficiency beside the model's and the textbook's.

#include <optional>
#include <string>
#include <vector>

#include "models/servo/mesh_load_probe.h"
#include "models/servo/servo_plant.h"
#include "models/servo/tooth_compliance.h"

namespace gearsim::sim {

/// A teeth mesh under the probe's torque (models/servo/mesh_load_probe.h).
struct LoadedToothMesh {
  double torque_Nm = 0.0;  // on the load gear: the motor's stall torque at the amplifier limit
  // Compliant teeth: the model's ISO 6336 stiffnesses and its own mode.
  std::optional<models::MeshCompliance> compliance;
  double physics_step_s = 0.0;
  double measured_mesh_stiffness_N_per_mm_um = 0.0;  // F / (b mean deflection)
  double loaded_te_pp_m = 0.0;
  double mesh_efficiency = 1.0, mesh_efficiency_formula = 1.0;  // measured; 1 - mu H_v
  std::vector<models::LoadedMeshSample> samples;                // the TE over a mesh period
};

/// A teeth-law mesh's geometry: its contact ratio and play, and the play's least and largest
/// along the driven wheel's revolution (the wheels' runout; both the play for exact wheels).
struct ToothMeshAnalysis {
  std::string mesh;  // motor_load, load_sensor
  double contact_ratio = 0.0;
  double play_rad = 0.0, play_min_rad = 0.0, play_max_rad = 0.0;
  std::vector<PlayAtAngle> along;         // with runout: the play at 360 places of the revolution
  std::optional<LoadedToothMesh> loaded;  // compliant teeth or friction on the flanks
};

/// The probe's torque: k_phi V_limit / R through the gearhead, at the load gear.
double ProbeTorqueAtLoad(const models::ServoParams& servo);

std::vector<ToothMeshAnalysis> AnalyzeToothMeshes(const models::ServoParams& servo,
                                                  double physics_step_s);

}  // namespace gearsim::sim
