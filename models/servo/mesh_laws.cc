#include "models/servo/mesh_laws.h"

#include <algorithm>
#include <cmath>

#include "models/servo/mesh_constraint.h"
#include "models/servo/tooth_contact.h"

namespace gearsim::models {

ContactState MeshLaw::ByTorque(bool touching, double torque_Nm, double driven_speed_rad_s) {
  if (!touching) return ContactState::kFree;
  const double direction = driven_speed_rad_s != 0.0 ? driven_speed_rad_s : 1.0;
  return torque_Nm * direction >= 0.0 ? ContactState::kDriving : ContactState::kBraking;
}

ContactState MeshLaw::ByFlank(double gap_rad, double driven_speed_rad_s) {
  return -gap_rad * (driven_speed_rad_s != 0.0 ? driven_speed_rad_s : 1.0) >= 0.0
             ? ContactState::kDriving
             : ContactState::kBraking;
}

RowMesh::RowMesh(btMultiBodyDynamicsWorld* world, const TrainLinks& links, const MeshGap& gap,
                 const MeshSpec& spec)
    : world_(world), gap_(gap), half_play_rad_(0.5 * spec.backlash_rad) {
  // The row acts on the links: d(delta)/d(q_link) = coefficient * factor.
  constraint_ = std::make_unique<MeshConstraint>(
      links.body, links.link[gap.driver], links.link[gap.driven],
      gap.coefficient_driver * links.factor[gap.driver],
      gap.coefficient_driven * links.factor[gap.driven], spec.backlash_rad, spec.restitution);
  world_->addMultiBodyConstraint(constraint_.get());
}

RowMesh::~RowMesh() { world_->removeMultiBodyConstraint(constraint_.get()); }

void RowMesh::AfterStep(const TrainLinks& links, const StepRecord& step) {
  dt_s_ = step.dt_s;
  if (constraint_->in_contact(dt_s_)) {
    last_loaded_ =
        ByTorque(true, torque_Nm(), links.sense[gap_.driven] * links.SpeedNow(gap_.driven));
  }
}

double RowMesh::torque_Nm() const { return constraint_->driven_torque_Nm(dt_s_); }

ContactState RowMesh::contact_state(double torque_Nm, double driven_speed_rad_s,
                                    double gap_rad) const {
  if (constraint_->in_contact(dt_s_)) return ByTorque(true, torque_Nm, driven_speed_rad_s);
  const bool on_flank =
      half_play_rad_ > 0.0 && std::abs(gap_rad) >= half_play_rad_ - MeshConstraint::kTouching_rad;
  if (!on_flank) return ContactState::kFree;
  if (last_loaded_ != ContactState::kFree) return last_loaded_;
  return ByFlank(gap_rad, driven_speed_rad_s);  // a flank it never loaded (a state set there)
}

int RowMesh::impacts() const { return constraint_->impacts(); }

void ElasticMesh::PreStep(TrainLinks& links, double kick_scale) {
  torque_Nm_ = 0.0;
  const double gap = gap_.Gap(links);
  const double half = 0.5 * spec_.backlash_rad;
  if (std::abs(gap) <= half) return;
  // Penetration p >= 0 past the flank the gap is at; flank = +1 upper, -1 lower.
  const double flank = gap > 0.0 ? 1.0 : -1.0;
  const double penetration = std::abs(gap) - half;
  const double penetration_speed = flank * gap_.GapSpeedNow(links);
  // Capped (ElastoBacklash): damping limited by the spring torque (no jump at first contact);
  // linear (Kelvin-Voigt): the damper as it is. Either way the total never pulls the teeth
  // together.
  const double spring = spec_.stiffness_Nm_per_rad * penetration;
  const double damper = spec_.damping_Nm_s_per_rad * penetration_speed;
  const bool capped = spec_.damper == ElasticDamper::kCapped;
  const double push = std::max(0.0, spring + (capped ? std::min(spring, damper) : damper));
  const double torque_along_delta = -flank * push;  // on the driven wheel, along +delta
  torque_Nm_ = torque_along_delta;
  // Generalized forces -dV/dq = torque_along_delta * d(delta)/dq for both wheels.
  links.AddTorque(gap_.driven, kick_scale * torque_along_delta * gap_.coefficient_driven);
  links.AddTorque(gap_.driver, kick_scale * torque_along_delta * gap_.coefficient_driver);
}

ContactState ElasticMesh::contact_state(double torque_Nm, double driven_speed_rad_s,
                                        double /*gap_rad*/) const {
  return ByTorque(torque_Nm != 0.0, torque_Nm, driven_speed_rad_s);
}

double ToothMesh::torque_Nm() const {
  // Along +delta on the driven wheel: its signal sense times the physical (+z) torque.
  return driven_sense_ * contact_->reading(mesh_).driven_torque_Nm;
}

ContactState ToothMesh::contact_state(double torque_Nm, double driven_speed_rad_s,
                                      double gap_rad) const {
  const bool touching = contact_->reading(mesh_).touching;
  if (touching && torque_Nm == 0.0) return ByFlank(gap_rad, driven_speed_rad_s);
  return ByTorque(touching, torque_Nm, driven_speed_rad_s);
}

int ToothMesh::impacts() const { return contact_->impacts(mesh_); }

const ToothMeshReading* ToothMesh::tooth_reading() const { return &contact_->reading(mesh_); }

void MergedRatio::AfterStep(const TrainLinks& links, const StepRecord& step) {
  if (end_ == End::kRotorEnd) {
    const int rotor = static_cast<int>(Body::kRotor);
    const double acceleration =
        links.sense[rotor] * (links.qd(rotor) - step.rotor_qd_before) / step.dt_s;
    torque_Nm_ =
        ratio_ * (step.kick_scale * (step.motor_torque_Nm - friction_ * step.rotor_speed_rad_s) -
                  inertia_kg_m2_ * acceleration);
    return;
  }
  const int sensor = static_cast<int>(Body::kSensorGear);
  torque_Nm_ = inertia_kg_m2_ * links.sense[sensor] *
               (links.qd(sensor) - links.previous_qd[sensor]) / step.dt_s;
}

ContactState MergedRatio::contact_state(double torque_Nm, double driven_speed_rad_s,
                                        double /*gap_rad*/) const {
  // A rigid ratio carries a load whenever its torque is above the solver's round-off.
  return ByTorque(std::abs(torque_Nm) > MeshConstraint::kMinContactTorque_Nm, torque_Nm,
                  driven_speed_rad_s);
}

}  // namespace gearsim::models
