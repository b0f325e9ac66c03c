#pragma once
// Owns one Bullet multibody world and everything it needs. One per run: runs never share a world.

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyMLCPConstraintSolver.h>

#include <functional>
#include <memory>

#include "models/servo/small_mlcp_solver.h"

namespace gearsim::models {

/// A multibody world for bodies that never collide (their colliders have group and mask 0):
/// collision detection and the predicted transforms that feed it are skipped, which is about a
/// tenth of a step of the gear train.
class CollisionFreeMultiBodyWorld final : public btMultiBodyDynamicsWorld {
 public:
  using btMultiBodyDynamicsWorld::btMultiBodyDynamicsWorld;
  void performDiscreteCollisionDetection() override {}

 protected:
  void predictUnconstraintMotion(btScalar) override {}
};

/// A multibody world that detects collisions and lets its owner adjust the contact points between
/// collision detection and the solve (the teeth law's compliance and friction per contact).
class ContactMultiBodyWorld final : public btMultiBodyDynamicsWorld {
 public:
  using btMultiBodyDynamicsWorld::btMultiBodyDynamicsWorld;
  std::function<void()> before_solve;
  void solveConstraints(btContactSolverInfo& info) override {
    if (before_solve) before_solve();
    btMultiBodyDynamicsWorld::solveConstraints(info);
  }
};

/// Without collision detection (the lumped mesh laws): our exact row solver inside Bullet's MLCP
/// solver. With it (the teeth law): Bullet's sequential-impulse multibody solver, since a tooth
/// contact has more rows than the exact solver takes and they are degenerate (every pair of one
/// mesh acts along nearly the same joint-space direction), which projected Gauss-Seidel handles.
struct BulletWorld {
  explicit BulletWorld(bool detect_collisions = false);
  ~BulletWorld();

  /// Exactly one step of dt_s: maxSubSteps = 0 makes Bullet take the given step as it is, with no
  /// fixed-step accumulator, no dropped or added substep and no interpolated state.
  void StepOnce(double dt_s) { world->stepSimulation(dt_s, 0); }

  /// Steps in which the exact row solver found no solution and Bullet fell back to Gauss-Seidel.
  int solver_fallbacks() const { return mlcp ? mlcp->getNumFallbacks() : 0; }

  std::unique_ptr<btDefaultCollisionConfiguration> configuration;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<SmallMlcpSolver> lcp;  // null when detecting collisions
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  btMultiBodyMLCPConstraintSolver* mlcp = nullptr;  // solver, when it is the exact one
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
  ContactMultiBodyWorld* contact_world = nullptr;  // world, when it detects collisions
};

}  // namespace gearsim::models
