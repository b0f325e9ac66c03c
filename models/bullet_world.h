#pragma once
// Owns one Bullet multibody world and everything it needs. One per run: runs never share a world.

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyMLCPConstraintSolver.h>

#include <memory>

#include "models/small_mlcp_solver.h"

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

struct BulletWorld {
  BulletWorld();
  ~BulletWorld();

  /// Exactly one step of dt_s: maxSubSteps = 0 makes Bullet take the given step as it is, with no
  /// fixed-step accumulator, no dropped or added substep and no interpolated state.
  void StepOnce(double dt_s) { world->stepSimulation(dt_s, 0); }

  /// Steps in which the exact row solver found no solution and Bullet fell back to Gauss-Seidel.
  int solver_fallbacks() const { return solver->getNumFallbacks(); }

  std::unique_ptr<btDefaultCollisionConfiguration> configuration;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<SmallMlcpSolver> lcp;
  std::unique_ptr<btMultiBodyMLCPConstraintSolver> solver;
  std::unique_ptr<CollisionFreeMultiBodyWorld> world;
};

}  // namespace gearsim::models
