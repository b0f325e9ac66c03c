#pragma once
// The teeth law: each wheel of a tooth mesh is a Bullet compound of one convex shape per tooth,
// the exact involute tooth of sim/core/gear_geometry.h given to GJK by its support function
// (ToothProfile; its core inset by the collision margin that Bullet adds back), attached to its
// multibody link as the link's collider. Exact, not polygonal: a polygon's facets turn the
// ratio by up to half a chord's angle (about 1 % for 16 chords), which at speed throws the
// driven wheel off the flank at every facet. The meshing wheels collide
// with each other only (collision groups), and Bullet's contacts between their teeth are the mesh.
//
// The world is scaled by settings.world_scale: Bullet's collision tolerances (contact breaking
// threshold 0.02, GJK's termination) are absolute and made for metre-sized bodies, and a tooth
// here is half a millimetre. Joint coordinates are angles, so the dynamics does not change.

#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <array>
#include <memory>
#include <vector>

#include "models/servo/gear_train_params.h"

namespace gearsim::models {

/// What the contacts of one tooth mesh did in the last step.
struct ToothMeshReading {
  double driven_torque_Nm = 0.0;  // about the driven wheel's axis, physical sense (+z)
  double driver_torque_Nm = 0.0;  // about the driver's axis, physical sense: with friction on
                                  // the flanks, more than the ratio of the driven torque
  double normal_force_N = 0.0;    // sum over the contact points, real newtons
  // Touching: a pair's flanks within the contact band (settings.contact_band_m): rigid contacts
  // hand the load between pairs and leave sub-micrometre gaps that are not the teeth leaving.
  bool touching = false;
  // Touching pairs whose contact lies on the path of contact (the line of action between the
  // tip circles, within the band): 1 or 2, in the proportion of the contact ratio.
  int pairs_in_contact = 0;
  double penetration_m = 0.0;  // the deepest overlap of the hulls (real metres, >= 0)
};

/// A wheel's teeth as one Bullet compound in world units: tooth k at phase_rad + k 2 pi / z, each
/// the exact involute tooth (ToothProfile) inset by the margin. The shapes are appended to `owned`.
btCompoundShape* MakeWheelShape(const InvoluteWheel& wheel, double phase_rad,
                                const ToothContactSettings& settings,
                                std::vector<std::unique_ptr<btCollisionShape>>& owned);

/// Where the teeth of a mesh touch, in world units: the two lines of action through the pitch
/// point, between the tip circles, widened by the contact band and by the wheels' eccentricities
/// (a ring off its axis carries its lines of action with it).
class ContactPath {
 public:
  ContactPath() = default;
  /// `centre_world`: the driver's and the driven wheel's centres; `band_m` real metres.
  ContactPath(const MeshGeometry& mesh, const InvoluteWheel& driver, const InvoluteWheel& driven,
              const std::array<btVector3, 2>& centre_world, double world_scale, double band_m);
  bool Contains(const btVector3& point) const;
  /// Where along its path of contact a point lies, in base pitches from the driven wheel's tip
  /// (0) to the driver's (the contact ratio), on the nearer line of action: for the pair
  /// stiffness along the path (gear_mechanics.h: PairStiffnessShare).
  double PathPosition(const btVector3& point) const;
  double band() const { return width_; }                    // world units
  double driven_tip_radius() const { return tip_driven_; }  // world units

 private:
  std::array<btVector3, 2> centre_;
  btVector3 pitch_point_, along_upper_, along_lower_;
  double tip_driver_ = 0.0, tip_driven_ = 0.0, width_ = 0.0, slack_ = 0.0;
  double base_pitch_ = 0.0, driven_tip_ = 0.0;  // world units; base pitches
};

/// What a teeth mesh's contact points carry besides the rigid contact (docs/model.md, "Tooth
/// compliance"): each pair's stiffness c' b PairStiffnessShare(s) with a damping of
/// damping_time_s times it, through Bullet's contact stiffness and damping (an implicit
/// spring-damper: F = k delta_(n+1) - c v_(n+1)), and Coulomb's mu on the flanks.
struct ToothContactLaw {
  bool compliant = false;
  double pair_N_per_m = 0.0;  // real units
  double damping_time_s = 0.0;
  double contact_ratio = 1.0;
  double friction = 0.0;
};

/// The contact processing threshold of one tooth pair (its manifold) for a step of dt_s: what
/// `reach` steps can close, `band + reach |gap speed| r_tip dt` (the speculative row of a pair
/// farther away could not act in this step; Bullet would otherwise solve a row for every pair
/// within its contact breaking threshold, 0.2 mm here), but 0 (overlap only) for a pair whose
/// closest points lie off the lines of action: a tip corner before the path of contact.
/// `gap_speed_rad_s` of the mesh at the driven wheel.
double SpeculationThreshold(const btPersistentManifold& pair, const ContactPath& path,
                            double gap_speed_rad_s, double dt_s, double reach);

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

  /// Before a step: sets every tooth pair's SpeculationThreshold. `gap_speed_rad_s[m]` per mesh,
  /// driven-wheel rad/s.
  void LimitSpeculation(const std::array<double, 3>& gap_speed_rad_s, double dt_s);
  /// Between collision detection and the solve (ContactMultiBodyWorld::before_solve): gives each
  /// contact point of a mesh its ToothContactLaw.
  void ApplyContactLaws();
  /// Reads the contact manifolds after a step of dt_s.
  void Read(double dt_s);
  const ToothMeshReading& reading(Mesh mesh) const { return reading_[static_cast<int>(mesh)]; }
  bool is_tooth_mesh(Mesh mesh) const { return tooth_mesh_[static_cast<int>(mesh)]; }
  /// Flank arrivals so far: steps that found the mesh touching after a step that did not.
  int impacts(Mesh mesh) const { return impacts_[static_cast<int>(mesh)]; }

 private:
  btMultiBodyDynamicsWorld* world_;
  double scale_;
  double reach_;  // ToothContactSettings::speculation_reach
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::array<std::unique_ptr<btMultiBodyLinkCollider>, 4> collider_;  // per body; rotor none
  std::array<btVector3, 4> centre_world_;
  std::array<bool, 3> tooth_mesh_{};
  std::array<ContactPath, 3> path_{};  // per tooth mesh
  std::array<ToothContactLaw, 3> law_{};
  bool shapes_contacts_ = false;  // some mesh is compliant or has friction
  // Which tooth mesh a manifold belongs to (0: none) and whether its body A is the driven wheel.
  struct Pairing {
    int mesh = 0;
    bool driven_is_a = false;
  };
  Pairing PairingOf(const btPersistentManifold& manifold) const;
  std::array<ToothMeshReading, 3> reading_{};
  std::array<int, 3> impacts_{};
};

}  // namespace gearsim::models
