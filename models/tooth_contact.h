#pragma once
// The teeth law: each wheel of a tooth mesh is a Bullet compound of one convex hull per tooth
// (the involute outline of sim/core/gear_geometry.h, inset by the collision margin that Bullet
// adds back), attached to its multibody link as the link's collider. The meshing wheels collide
// with each other only (collision groups), and Bullet's contacts between their teeth are the mesh.
//
// The world is scaled by settings.world_scale: Bullet's collision tolerances (contact breaking
// threshold 0.02, GJK's termination) are absolute and made for metre-sized bodies, and a tooth
// here is half a millimetre. Joint coordinates are angles, so the dynamics does not change.

#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <array>
#include <memory>
#include <vector>

#include "models/gear_train.h"

namespace gearsim::models {

/// What the contacts of one tooth mesh did in the last step.
struct ToothMeshReading {
  double driven_torque_Nm = 0.0;  // about the driven wheel's axis, physical sense (+z)
  double normal_force_N = 0.0;    // sum over the contact points, real newtons
  // Tooth pairs touching while the mesh carries load: pairs whose flanks are within the outlines'
  // own tolerance (2 x FlankChordError of each wheel) of touching. Rigid teeth put the whole load
  // on one pair; the other pair of a two-pair zone still touches within that tolerance.
  int pairs_in_contact = 0;
};

class ToothContact {
 public:
  /// Makes the colliders of the three wheel links (link_of[body] for motor, load and sensor
  /// gear): tooth compounds for wheels in a tooth mesh, plain cylinders that collide with nothing
  /// for the others (Bullet solves multibody rows only on links with a collider).
  ToothContact(const GearTrainParams& params, const TrainLayout& layout,
               btMultiBodyDynamicsWorld* world, btMultiBody* body,
               const std::array<int, 4>& link_of);
  ~ToothContact();
  ToothContact(const ToothContact&) = delete;
  ToothContact& operator=(const ToothContact&) = delete;

  /// Reads the contact manifolds after a step of dt_s.
  void Read(double dt_s);
  const ToothMeshReading& reading(Mesh mesh) const { return reading_[static_cast<int>(mesh)]; }
  bool is_tooth_mesh(Mesh mesh) const { return tooth_mesh_[static_cast<int>(mesh)]; }
  /// Flank arrivals so far: steps that found the mesh in contact after a step without contact.
  int impacts(Mesh mesh) const { return impacts_[static_cast<int>(mesh)]; }

 private:
  const GearTrainParams& params_;
  btMultiBodyDynamicsWorld* world_;
  double scale_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::array<std::unique_ptr<btMultiBodyLinkCollider>, 4> collider_;  // per body; rotor none
  std::array<btVector3, 4> centre_world_;
  std::array<bool, 3> tooth_mesh_{};
  std::array<double, 3> touching_world_{};  // per mesh, world units
  std::array<ToothMeshReading, 3> reading_{};
  std::array<int, 3> impacts_{};
};

}  // namespace gearsim::models
