#pragma once
// A teeth mesh under load, as the simulation sees it: one wheel rolled slowly through a mesh
// period against a torque on the other, on the train's own copy, and what the contacts give:
// the static transmission error (the deflection along the line of action), the stiffness it
// implies, and with friction on the flanks the power the mesh loses (docs/model.md, "Tooth
// compliance" and "Tooth friction").

#include <vector>

#include "models/servo/gear_train.h"

namespace gearsim::models {

struct LoadedMeshSample {
  double roll_rad = 0.0;      // the driven wheel's turn from the probe's start
  double deflection_m = 0.0;  // along the line of action: the loaded minus the rigid TE
  int pairs = 0;              // tooth pairs on the path of contact
};

struct LoadedMesh {
  double torque_Nm = 0.0;                 // at the driven wheel
  double force_N = 0.0;                   // along the line of action, torque / r_b2
  std::vector<LoadedMeshSample> samples;  // kLoadSamples over one angular pitch of the driven
  double mean_deflection_m = 0.0;         // over every step of the roll
  double te_peak_to_peak_m = 0.0;         // of the deflection
  double efficiency = 1.0;                // driven power over driver power, summed over the roll
  /// force / mean deflection: the mesh stiffness as a static test reads it (N/m).
  double measured_stiffness_N_per_m() const { return force_N / mean_deflection_m; }
};

/// On its own copy of the train: the mesh's outer wheel (the motor gear for motor_load, the sensor
/// gear for load_sensor; the load gear is in both) is made 1e6 times heavier and turned at a
/// constant speed through one angular pitch of the driven wheel in LoadRollStepsOf's steps, after
/// a quarter as many at that speed, against `torque_Nm` on the load gear (braking it for
/// motor_load, driving it for load_sensor: the driver always pushes the driven wheel). The other
/// mesh, unless it is a rigid ratio, is opened to a 10 deg dead zone and its wheels carried at the
/// ideal ratio. The rigid reference is the same roll with rigid teeth, which leave no measurable
/// deflection (docs/model.md, "Tooth contact": 3e-5 um of TE); the deflection is the difference of
/// the gap, times the driven wheel's base radius. Works for rigid teeth too (deflection 0).
LoadedMesh MeasureLoadedMesh(const GearTrainParams& params, Mesh mesh, double torque_Nm,
                             double physics_step_s);

inline constexpr int kLoadSettleSteps = 1000;
inline constexpr int kLoadRollSteps = 4000;
inline constexpr int kLoadSamples = 200;
/// Quasi-static: a compliant mesh's roll lasts at least this many periods of its own mode, so that
/// its ringing where a pair comes in or leaves dies out within the roll (at the default step the
/// shipped steel wheels' 4000 steps are 1128 periods; polyamide's, at 340 Hz, 136).
inline constexpr double kLoadRollModePeriods = 200.0;

struct LoadRollSteps {
  int settle = kLoadSettleSteps, roll = kLoadRollSteps;
};
/// kLoadRollSteps, or more for a compliant mesh whose mode needs them at this step (a whole
/// multiple of kLoadSamples), and settling a quarter of that.
LoadRollSteps LoadRollStepsOf(const GearTrainParams& params, Mesh mesh, double physics_step_s);

}  // namespace gearsim::models
