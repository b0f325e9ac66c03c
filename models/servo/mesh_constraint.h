#pragma once
// A gear mesh with play as a Bullet multibody constraint of our own: Bullet's gear constraints
// have no backlash, so this one builds its rows from the gap each step.

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>

#include <cmath>

namespace gearsim::models {

/// Couples two revolute links of one multibody through the gap coordinate
///   delta = coefficient_driver * q_driver + coefficient_driven * q_driven   (rad at driven wheel)
/// with |delta| <= backlash / 2.
///
/// backlash 0: a bilateral row  d(delta)/dt = -erp delta / dt  (an exact ratio).
/// backlash > 0: one unilateral row on the flank the gap is heading for (the sign of the gap
/// predicted one step ahead), in the flank distance  c = b/2 - flank * delta >= 0  with impulse
/// >= 0 (a gap-aware transmission row whose bound side flips with the gap). The row is always
/// handed to the solver, speculatively: while separated it asks only that the flank is not
/// crossed within this step, dc/dt >= -c/dt, so it is inactive until an approach would pass the
/// flank, and then lands the teeth exactly on it at any speed below b/dt (no tunnelling).
/// Restitution e: a row that caught an approach at speed v asks in the next step for a
/// separation speed of at least e v (the impact time is resolved to one step).
class MeshConstraint final : public btMultiBodyConstraint {
 public:
  MeshConstraint(btMultiBody* body, int driver_link, int driven_link, double coefficient_driver,
                 double coefficient_driven, double backlash_rad, double restitution);

  double gap_rad() const;
  /// Generalized torque the rows applied on the driven link in the last solve, along +delta.
  double driven_torque_Nm(double dt_s) const;
  /// True while the row carried a torque above round-off in the last solve.
  bool in_contact(double dt_s) const {
    return std::abs(driven_torque_Nm(dt_s)) > kMinContactTorque_Nm;
  }
  /// Impacts so far (a separated flank that caught an approach), and the last approach speed.
  int impacts() const { return impacts_; }
  double last_impact_speed_rad_s() const { return last_impact_speed_rad_s_; }

  /// Below this the row's torque is solver round-off (motor torques are 1e-4..1e-1 N m).
  static constexpr double kMinContactTorque_Nm = 1e-12;
  /// Flank distances below this count as touching: rounding of the angles, not a gap.
  static constexpr double kTouching_rad = 1e-12;

  void finalizeMultiDof() override;
  int getIslandIdA() const override;
  int getIslandIdB() const override;
  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override;
  void debugDraw(btIDebugDraw*) override {}

 private:
  int IslandOf(int link) const;
  void AddRow(double direction, double target_speed, btMultiBodyConstraintArray& rows,
              btMultiBodyJacobianData& data, const btContactSolverInfo& info, double lower);

  double coefficient_driver_;
  double coefficient_driven_;
  double half_backlash_rad_;
  double restitution_;
  // The row of the previous solve: its flank (+1 upper, -1 lower, 0 bilateral), whether it was
  // separated, and how fast it approached; an impact is a separated row that took impulse.
  double flank_ = 0.0;
  bool was_separated_ = true;
  double approach_speed_ = 0.0;
  int impacts_ = 0;
  double last_impact_speed_rad_s_ = 0.0;
};

}  // namespace gearsim::models
