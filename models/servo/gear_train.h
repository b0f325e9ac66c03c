#pragma once
// The servo's mechanics: rotor, gearhead, and the three-wheel external train, as one Bullet
// btMultiBody, each mesh by its law (mesh_laws.h). Bullet types stay in the .cc files and in
// mesh_laws.h, mesh_constraint.h and tooth_contact.h.

#include <memory>

#include "models/servo/gear_train_params.h"

namespace gearsim::models {

/// Featherstone multibody with one revolute link per body and one gap-aware constraint per mesh.
/// All angles and speeds read and written here are in the signal sense (positive load angle =
/// positive direction of the loop); the multibody keeps each wheel's physical sense.
class GearTrain {
 public:
  explicit GearTrain(const GearTrainParams& params);
  ~GearTrain();
  GearTrain(const GearTrain&) = delete;
  GearTrain& operator=(const GearTrain&) = delete;

  /// Torque on the rotor in the motor's sense (positive drives the load positive), held for the
  /// next physics step. Friction and elastic mesh torques are added in PreStep.
  void SetMotorTorque(double torque_Nm);
  /// An external torque on the load gear (signal sense), held for the next physics steps.
  void SetLoadTorque(double torque_Nm);
  void PreStep();
  void StepPhysics(double dt_s);
  /// The step scheme (step_scheme.h), which the motor's voltage follows too: under kLeapfrog a
  /// step from a state set kicks over [t, t + dt/2] only (docs/model.md, section 7a), every
  /// torque at half, the load torque excepted.
  const StepSchemePolicy& scheme() const;

  double angle_rad(Body body) const;
  double speed_rad_s(Body body) const;
  /// Gap of a mesh in driven-wheel rad: driven angle minus the ideal-ratio image of the driver.
  double gap_rad(Mesh mesh) const;
  /// Torque the mesh transmits to its driven wheel in the last step (signal sense, N m).
  double mesh_torque_Nm(Mesh mesh) const;
  ContactState contact_state(Mesh mesh) const;
  /// Teeth law: tooth pairs touching on the path of contact in the last step (tooth_contact.h),
  /// and the sum of the contact normal forces (N, real units). 0 for the lumped laws.
  int tooth_pairs_in_contact(Mesh mesh) const;
  double normal_force_N(Mesh mesh) const;
  /// Teeth law: the torque the contacts put on the mesh's driver (signal sense, N m), which with
  /// friction on the flanks differs from the ratio times mesh_torque_Nm; 0 for the lumped laws.
  double driver_torque_Nm(Mesh mesh) const;
  /// Teeth law: the deepest overlap of the tooth hulls at the last step (m, real), what the rigid
  /// contact leaves; 0 for the lumped laws.
  double penetration_m(Mesh mesh) const;

  /// Dead-zone impacts of a mesh so far (teeth that crossed the play and hit a flank); the
  /// elastic law and zero play have none.
  int impacts(Mesh mesh) const;

  /// Steps whose mesh rows the exact solver could not solve (Bullet then used its approximate
  /// Gauss-Seidel); 0 in a healthy run.
  int solver_fallbacks() const;

  /// Sets angles and speeds (signal sense) directly, for tests and initial conditions.
  void SetState(Body body, double angle_rad, double speed_rad_s);

  const GearTrainParams& params() const { return params_; }

 private:
  struct Impl;
  GearTrainParams params_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gearsim::models
