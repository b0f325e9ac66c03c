#include "models/servo/gear_train.h"

#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "models/bullet_world.h"
#include "models/servo/gear_train_indices.h"
#include "models/servo/mesh_laws.h"
#include "models/servo/tooth_contact.h"
#include "sim/core/errors.h"
#include "sim/core/units.h"

namespace gearsim::models {

using namespace train_indices;

struct GearTrain::Impl {
  explicit Impl(bool with_teeth, StepScheme scheme) : bullet(with_teeth), teeth(with_teeth) {
    links.sense = PhysicalSense();
    links.scheme = StepSchemePolicy(scheme);
  }
  BulletWorld bullet;  // declared first: destroyed last
  bool teeth;
  TrainLinks links;  // the multibody's links and the step scheme, as the mesh laws see them
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::unique_ptr<ToothContact> tooth_contact;  // the teeth law's colliders and readings
  std::array<MeshGap, kMeshes> gaps{};
  std::array<std::unique_ptr<MeshLaw>, kMeshes> laws;  // one per mesh (mesh_laws.h)
  std::array<double, 4> ratio{};
  double motor_torque_Nm = 0.0;
  double load_torque_Nm = 0.0;

  ~Impl() {
    for (auto& law : laws) law.reset();
    for (auto& c : colliders) bullet.world->removeCollisionObject(c.get());
    if (bullet.contact_world) bullet.contact_world->before_solve = nullptr;
    tooth_contact.reset();
    if (links.body) {
      bullet.world->removeMultiBody(links.body);
      delete links.body;
    }
  }

  // Bullet moves the colliders to the links at the end of a step; after the joints are set by
  // hand (construction, SetState) the next collision detection would see the old poses.
  void SyncColliders() {
    btAlignedObjectArray<btQuaternion> rotation;
    btAlignedObjectArray<btVector3> origin;
    links.body->forwardKinematics(rotation, origin);
    links.body->updateCollisionObjectWorldTransforms(rotation, origin);
  }

  // The constructor's steps: which link each body rides on, the multibody of those links, the
  // teeth law's colliders or the lumped laws' row colliders, and each mesh's law.
  void LinkBodies(const GearTrainParams& params);
  void BuildMultiBody(const GearTrainParams& params, const std::array<double, 4>& inertia);
  void AddTeeth(const GearTrainParams& params);
  void AddRowColliders(const GearTrainParams& params);
  void AddMeshLaws(const GearTrainParams& params, const std::array<double, 4>& inertia);
  // Each link's own body, whose angle is the joint's (factor 1) and whose pose it takes: its
  // first wheel (the motor gear for a merged rotor, the load gear for a merged sensor gear), else
  // the rotor.
  std::array<int, 4> OwnBodies() const {
    std::array<int, 4> own = {0, -1, -1, -1};
    for (int i = kBodies - 1; i >= 1; --i) own[links.link[i]] = i;
    return own;
  }
  int link_count() const { return links.link.back() + 1; }
};

namespace {

// The wheel each body is (the rotor's size stands in for the motor gear's: it has no wheel).
std::array<const GearSpec*, 4> WheelsOf(const GearTrainParams& p) {
  return {&p.motor_gear, &p.motor_gear, &p.load_gear, &p.sensor_gear};
}

}  // namespace

// The rotor rides on the motor gear's link (turned N times as far) when the gearhead is a rigid
// ratio, the sensor gear on the load gear's (turned by their physical ratio) when the load-sensor
// mesh is; the teeth law keeps the sensor gear's own link for its colliders.
void GearTrain::Impl::LinkBodies(const GearTrainParams& params) {
  auto rigid = [](const MeshSpec& spec) {
    return spec.backlash_rad == 0.0 && spec.law != ContactLaw::kTeeth;
  };
  const bool merge = params.merge_rigid_ratios;
  const bool rotor_rides = teeth || (merge && rigid(params.gearhead));
  const bool sensor_rides = !teeth && merge && rigid(params.load_sensor);
  const int motor_link = rotor_rides ? 0 : 1;
  links.link = {0, motor_link, motor_link + 1, sensor_rides ? motor_link + 1 : motor_link + 2};
  const int sensor = Index(Body::kSensorGear), load = Index(Body::kLoadGear);
  const std::array<double, 4>& sense = links.sense;
  links.factor = {rotor_rides ? params.gearhead_ratio : 1.0, 1.0, 1.0,
                  sensor_rides ? ratio[sensor] / ratio[load] * sense[load] / sense[sensor] : 1.0};
}

// The wheels stand where the renderer draws them (LayoutOf), in Bullet's world: scaled for the
// teeth law's contact shapes; the lumped laws' joints do not depend on it (every axis is z, every
// centre of mass on its axis), and the rotor sits behind the motor gear.
void GearTrain::Impl::BuildMultiBody(const GearTrainParams& params,
                                     const std::array<double, 4>& inertia) {
  const std::array<const GearSpec*, 4> gear = WheelsOf(params);
  const std::array<int, 4> own = OwnBodies();
  std::array<btVector3, 4> centre;
  const TrainLayout layout = LayoutOf(params);
  const double scale = teeth ? params.tooth_contact.world_scale : 1.0;
  for (int i = 0; i < kBodies; ++i) {
    centre[i] = btVector3(layout.centre_m[i][0], layout.centre_m[i][1], i == 0 ? -0.03 : 0) * scale;
  }
  btMultiBody* body = new btMultiBody(link_count(), 0.0, btVector3(0, 0, 0), /*fixedBase=*/true,
                                      /*canSleep=*/false);
  links.body = body;
  for (int l = 0; l < link_count(); ++l) {
    const int i = own[l];
    const double radius = i == 0 ? 0.01 : gear[i]->pitch_radius_m();
    const double mass = i == 0 ? 0.05 : gear[i]->mass_kg;
    const double transverse = 0.25 * mass * radius * radius;
    // A link's inertia about its joint: every body on it reflected, e.g. J_mg + N^2 J_m.
    double axial = 0.0;
    for (int b = 0; b < kBodies; ++b) {
      if (links.link[b] == l) axial += links.factor[b] * links.factor[b] * inertia[b];
    }
    body->setupRevolute(l, mass, btVector3(transverse, transverse, axial), -1,
                        btQuaternion::getIdentity(), btVector3(0, 0, 1), centre[i],
                        btVector3(0, 0, 0), true);
  }
  body->finalizeMultiDof();
  body->setLinearDamping(0.0);
  body->setAngularDamping(0.0);
  body->setMaxCoordinateVelocity(kMaxJointSpeed_rad_s);
  body->setHasSelfCollision(teeth);
  body->setUseGyroTerm(false);  // every wheel spins about its principal axis
  bullet.world->addMultiBody(body);
  bullet.world->getSolverInfo().m_numIterations =
      teeth ? params.tooth_contact.solver_iterations : params.solver_iterations;
}

void GearTrain::Impl::AddTeeth(const GearTrainParams& params) {
  btContactSolverInfo& solver = bullet.world->getSolverInfo();
  solver.m_erp2 = params.tooth_contact.erp;
  solver.m_restitutionVelocityThreshold = 0.0;  // in world units: the scaled speeds
  tooth_contact = std::make_unique<ToothContact>(params, LayoutOf(params), bullet.world.get(),
                                                 links.body, links.link);
  bullet.contact_world->before_solve = [contact = tooth_contact.get()] {
    contact->ApplyContactLaws();
  };
  SyncColliders();
}

// Bullet solves multibody constraint rows only on links that have a collider; group and mask 0
// keep them out of collision detection.
void GearTrain::Impl::AddRowColliders(const GearTrainParams& params) {
  const std::array<const GearSpec*, 4> gear = WheelsOf(params);
  const std::array<int, 4> own = OwnBodies();
  btMultiBody* body = links.body;
  for (int l = 0; l < link_count(); ++l) {
    const int i = own[l];
    const double radius = i == 0 ? 0.01 : gear[i]->pitch_radius_m();
    shapes.push_back(std::make_unique<btCylinderShapeZ>(btVector3(radius, radius, 0.002)));
    auto collider = std::make_unique<btMultiBodyLinkCollider>(body, l);
    collider->setCollisionShape(shapes.back().get());
    collider->setWorldTransform(body->getLink(l).m_cachedWorldTransform);
    collider->setActivationState(DISABLE_DEACTIVATION);
    bullet.world->addCollisionObject(collider.get(), 0, 0);
    body->getLink(l).m_collider = collider.get();
    colliders.push_back(std::move(collider));
  }
}

// Each mesh's gap coordinate and law (mesh_laws.h): a merged ratio where its wheels share a link,
// the teeth where they touch through their colliders, the spring-damper for an elastic mesh with
// play, else rigid rows (with play, the dead zone; without, the exact ratio).
void GearTrain::Impl::AddMeshLaws(const GearTrainParams& params,
                                  const std::array<double, 4>& inertia) {
  const std::array<double, 4>& sense = links.sense;
  for (int m = 0; m < kMeshes; ++m) {
    const int a = Index(kMeshEnds[m].driver);
    const int b = Index(kMeshEnds[m].driven);
    // delta = theta_b - (r_b / r_a) theta_a in signal angles, theta = sense * q.
    gaps[m] = {a, b, -(ratio[b] / ratio[a]) * sense[a], sense[b]};
    const Mesh mesh = static_cast<Mesh>(m);
    const MeshSpec& spec = params.mesh(mesh);
    if (links.link[a] == links.link[b]) {
      laws[m] = mesh == Mesh::kGearhead
                    ? std::make_unique<MergedRatio>(
                          MergedRatio::End::kRotorEnd, params.rotor_inertia_kg_m2,
                          params.gearhead_ratio, params.rotor_friction_Nm_s_per_rad)
                    : std::make_unique<MergedRatio>(MergedRatio::End::kSensorEnd, inertia[b]);
    } else if (spec.law == ContactLaw::kTeeth) {
      laws[m] = std::make_unique<ToothMesh>(tooth_contact.get(), mesh, sense[b]);
    } else if (spec.law == ContactLaw::kElastic && spec.backlash_rad > 0.0) {
      laws[m] = std::make_unique<ElasticMesh>(gaps[m], spec);
    } else {
      laws[m] = std::make_unique<RowMesh>(bullet.world.get(), links, gaps[m], spec);
    }
  }
}

GearTrain::GearTrain(const GearTrainParams& params)
    : params_(params),
      impl_(std::make_unique<Impl>(params.has_tooth_contact(), params.step_scheme)) {
  Impl& s = *impl_;
  s.ratio = RatiosToLoad(params_);
  const std::array<double, 4> inertia = ResolveInertias(params_);
  s.LinkBodies(params_);
  s.BuildMultiBody(params_, inertia);
  if (s.teeth) {
    s.AddTeeth(params_);
  } else {
    s.AddRowColliders(params_);
  }
  s.AddMeshLaws(params_, inertia);
}

GearTrain::~GearTrain() = default;

void GearTrain::SetMotorTorque(double torque_Nm) { impl_->motor_torque_Nm = torque_Nm; }
void GearTrain::SetLoadTorque(double torque_Nm) { impl_->load_torque_Nm = torque_Nm; }
const StepSchemePolicy& GearTrain::scheme() const { return impl_->links.scheme; }

void GearTrain::PreStep() {
  Impl& s = *impl_;
  TrainLinks& t = s.links;
  const int rotor = Index(Body::kRotor);
  const int load = Index(Body::kLoadGear);
  const double kick = t.scheme.kick_scale();
  t.AddTorque(rotor, kick * (t.sense[rotor] * s.motor_torque_Nm -
                             params_.rotor_friction_Nm_s_per_rad * t.SpeedNow(rotor)));
  t.AddTorque(load, t.sense[load] * s.load_torque_Nm -
                        kick * params_.load_friction_Nm_s_per_rad * t.SpeedNow(load));
  for (auto& law : s.laws) law->PreStep(t, kick);
}

void GearTrain::StepPhysics(double dt_s) {
  Impl& s = *impl_;
  TrainLinks& t = s.links;
  const int rotor = Index(Body::kRotor);
  StepRecord step;
  step.dt_s = dt_s;
  step.kick_scale = t.scheme.kick_scale();
  step.motor_torque_Nm = s.motor_torque_Nm;
  step.rotor_speed_rad_s = t.sense[rotor] * t.SpeedNow(rotor);  // as PreStep's friction saw it
  step.rotor_qd_before = t.qd(rotor);
  for (int i = 0; i < kBodies; ++i) t.previous_qd[i] = t.qd(i);
  if (s.teeth) {
    std::array<double, kMeshes> gap_speed{};
    for (int m = 0; m < kMeshes; ++m) gap_speed[m] = s.gaps[m].GapSpeed(t);
    s.tooth_contact->LimitSpeculation(gap_speed, dt_s);
  }
  s.bullet.StepOnce(dt_s);
  t.scheme.Stepped();
  if (s.teeth) s.tooth_contact->Read(dt_s);
  for (auto& law : s.laws) law->AfterStep(t, step);
}

double GearTrain::angle_rad(Body body) const {
  return impl_->links.sense[Index(body)] * impl_->links.q(Index(body));
}

double GearTrain::speed_rad_s(Body body) const {
  return impl_->links.sense[Index(body)] * impl_->links.SpeedNow(Index(body));
}

double GearTrain::gap_rad(Mesh mesh) const { return impl_->gaps[Index(mesh)].Gap(impl_->links); }

double GearTrain::mesh_torque_Nm(Mesh mesh) const { return impl_->laws[Index(mesh)]->torque_Nm(); }

ContactState GearTrain::contact_state(Mesh mesh) const {
  const int m = Index(mesh);
  return impl_->laws[m]->contact_state(mesh_torque_Nm(mesh), speed_rad_s(kMeshEnds[m].driven),
                                       gap_rad(mesh));
}

int GearTrain::solver_fallbacks() const { return impl_->bullet.solver_fallbacks(); }

int GearTrain::impacts(Mesh mesh) const { return impl_->laws[Index(mesh)]->impacts(); }

int GearTrain::tooth_pairs_in_contact(Mesh mesh) const {
  const ToothMeshReading* reading = impl_->laws[Index(mesh)]->tooth_reading();
  return reading ? reading->pairs_in_contact : 0;
}

double GearTrain::penetration_m(Mesh mesh) const {
  const ToothMeshReading* reading = impl_->laws[Index(mesh)]->tooth_reading();
  return reading ? reading->penetration_m : 0.0;
}

double GearTrain::normal_force_N(Mesh mesh) const {
  const ToothMeshReading* reading = impl_->laws[Index(mesh)]->tooth_reading();
  return reading ? reading->normal_force_N : 0.0;
}

double GearTrain::driver_torque_Nm(Mesh mesh) const {
  const ToothMeshReading* reading = impl_->laws[Index(mesh)]->tooth_reading();
  const int driver = Index(kMeshEnds[Index(mesh)].driver);
  return reading ? impl_->links.sense[driver] * reading->driver_torque_Nm : 0.0;
}

void GearTrain::SetState(Body body, double angle_rad, double speed_rad_s) {
  const int i = Index(body);
  TrainLinks& t = impl_->links;
  // A merged rotor and the motor gear share one link: setting either sets both.
  t.body->setJointPos(t.link[i], t.sense[i] * angle_rad / t.factor[i]);
  t.body->setJointVel(t.link[i], t.sense[i] * speed_rad_s / t.factor[i]);
  if (impl_->teeth) impl_->SyncColliders();
  t.scheme.Restart();  // the speed set is the speed now: leapfrog starts again
}

}  // namespace gearsim::models
