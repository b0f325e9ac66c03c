#include "models/bullet_world.h"

namespace gearsim::models {

BulletWorld::BulletWorld()
    : configuration(std::make_unique<btDefaultCollisionConfiguration>()),
      dispatcher(std::make_unique<btCollisionDispatcher>(configuration.get())),
      broadphase(std::make_unique<btDbvtBroadphase>()),
      lcp(std::make_unique<SmallMlcpSolver>()),
      solver(std::make_unique<btMultiBodyMLCPConstraintSolver>(lcp.get())),
      world(std::make_unique<CollisionFreeMultiBodyWorld>(dispatcher.get(), broadphase.get(),
                                                          solver.get(), configuration.get())) {
  world->setGravity(btVector3(0, 0, 0));
}

BulletWorld::~BulletWorld() = default;

}  // namespace gearsim::models
