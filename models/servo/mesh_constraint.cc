#include "models/servo/mesh_constraint.h"

#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <algorithm>

namespace gearsim::models {
namespace {
constexpr btScalar kMaxImpulse = SIMD_INFINITY;
}  // namespace

MeshConstraint::MeshConstraint(btMultiBody* body, int driver_link, int driven_link,
                               double coefficient_driver, double coefficient_driven,
                               double backlash_rad, double restitution)
    // Both links belong to `body`, so the whole row lives in body A's Jacobian and side B is the
    // fixed world (as in Bullet's point-to-point rows): the solver then computes the response of
    // the multibody to the row once instead of twice.
    : btMultiBodyConstraint(body, nullptr, driver_link, driven_link, 1, backlash_rad > 0.0,
                            MULTIBODY_CONSTRAINT_GEAR),
      coefficient_driver_(coefficient_driver),
      coefficient_driven_(coefficient_driven),
      half_backlash_rad_(0.5 * backlash_rad),
      restitution_(restitution) {
  m_maxAppliedImpulse = kMaxImpulse;
  finalizeMultiDof();  // sizes m_data, so the impulse reads 0 before the first step
}

void MeshConstraint::finalizeMultiDof() {
  allocateJacobiansMultiDof();
  m_numDofsFinalized = m_jacSizeBoth;
}

int MeshConstraint::IslandOf(int link) const {
  const btMultiBodyLinkCollider* collider = m_bodyA->getLink(link).m_collider;
  return collider ? collider->getIslandTag() : -1;
}

int MeshConstraint::getIslandIdA() const { return IslandOf(m_linkA); }
int MeshConstraint::getIslandIdB() const { return IslandOf(m_linkB); }

double MeshConstraint::gap_rad() const {
  return coefficient_driver_ * m_bodyA->getJointPos(m_linkA) +
         coefficient_driven_ * m_bodyA->getJointPos(m_linkB);
}

double MeshConstraint::driven_torque_Nm(double dt_s) const {
  // The bilateral row pushes along +delta; a flank row pushes away from its flank.
  const double direction = flank_ == 0.0 ? 1.0 : -flank_;
  return direction * m_data[0] / dt_s;
}

void MeshConstraint::AddRow(double direction, double target_speed, btMultiBodyConstraintArray& rows,
                            btMultiBodyJacobianData& data, const btContactSolverInfo& info,
                            double lower) {
  const int offset_driver = 6 + m_bodyA->getLink(m_linkA).m_dofOffset;
  const int offset_driven = 6 + m_bodyA->getLink(m_linkB).m_dofOffset;
  btScalar* jacobian = jacobianA(0);
  jacobian[offset_driver] = direction * coefficient_driver_;
  jacobian[offset_driven] = direction * coefficient_driven_;

  btMultiBodySolverConstraint& solver_row = rows.expandNonInitializing();
  solver_row.m_solverBodyIdA = data.m_fixedBodyId;
  solver_row.m_solverBodyIdB = data.m_fixedBodyId;
  const btVector3 zero(0, 0, 0);
  // Position error 0: the whole target (including any position correction) is target_speed.
  fillMultiBodyConstraint(solver_row, data, jacobian, nullptr, zero, zero, zero, zero, 0.0, info,
                          lower, kMaxImpulse, false, 1.0, false, target_speed);
  solver_row.m_orgConstraint = this;
  solver_row.m_orgDofIndex = 0;
  // The row acts on joint coordinates only: no Cartesian normals for the rigid-body path.
  solver_row.m_contactNormal1.setZero();
  solver_row.m_contactNormal2.setZero();
  solver_row.m_relpos1CrossNormal.setZero();
  solver_row.m_relpos2CrossNormal.setZero();
}

void MeshConstraint::createConstraintRows(btMultiBodyConstraintArray& rows,
                                          btMultiBodyJacobianData& data,
                                          const btContactSolverInfo& info) {
  if (m_numDofsFinalized != m_jacSizeBoth) finalizeMultiDof();
  const double dt = info.m_timeStep;
  const double gap = gap_rad();
  if (half_backlash_rad_ == 0.0) {
    AddRow(1.0, -info.m_erp * gap / dt, rows, data, info, -kMaxImpulse);
    return;
  }

  const double gap_speed = coefficient_driver_ * m_bodyA->getJointVel(m_linkA) +
                           coefficient_driven_ * m_bodyA->getJointVel(m_linkB);
  const double flank = gap + gap_speed * dt >= 0.0 ? 1.0 : -1.0;
  const double distance = half_backlash_rad_ - flank * gap;
  // A separated row on this flank that took impulse last step caught an impact: bounce now.
  const bool impacted = flank == flank_ && was_separated_ && in_contact(dt);
  double target = distance > 0.0 ? -distance / dt : -info.m_erp * distance / dt;
  if (impacted) {
    target = std::max(target, restitution_ * approach_speed_);
    ++impacts_;
    last_impact_speed_rad_s_ = approach_speed_;
  }
  flank_ = flank;
  was_separated_ = distance > kTouching_rad;
  approach_speed_ = std::max(0.0, flank * gap_speed);
  // Along the row, c = b/2 - flank * delta grows with -flank * delta.
  AddRow(-flank, target, rows, data, info, 0.0);
}

}  // namespace gearsim::models
