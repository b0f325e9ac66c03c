#pragma once
// Owns one Bullet multibody world and everything it needs. One per run: runs never share a world.

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyMLCPConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include <memory>

#include "models/small_mlcp_solver.h"

namespace gearsim::models {

struct BulletWorld {
  BulletWorld();
  ~BulletWorld();

  /// Exactly one step of dt_s: maxSubSteps = 0 makes Bullet take the given step as it is, with no
  /// fixed-step accumulator, no dropped or added substep and no interpolated state.
  void StepOnce(double dt_s) { world->stepSimulation(dt_s, 0); }

  std::unique_ptr<btDefaultCollisionConfiguration> configuration;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<SmallMlcpSolver> lcp;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
};

}  // namespace gearsim::models
