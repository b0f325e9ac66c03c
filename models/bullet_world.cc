#include "models/bullet_world.h"

namespace gearsim::models {

BulletWorld::BulletWorld(bool detect_collisions)
    : configuration(std::make_unique<btDefaultCollisionConfiguration>()),
      dispatcher(std::make_unique<btCollisionDispatcher>(configuration.get())),
      broadphase(std::make_unique<btDbvtBroadphase>()) {
  if (detect_collisions) {
    solver = std::make_unique<btMultiBodyConstraintSolver>();
    world = std::make_unique<btMultiBodyDynamicsWorld>(dispatcher.get(), broadphase.get(),
                                                       solver.get(), configuration.get());
  } else {
    lcp = std::make_unique<SmallMlcpSolver>();
    auto exact = std::make_unique<btMultiBodyMLCPConstraintSolver>(lcp.get());
    mlcp = exact.get();
    solver = std::move(exact);
    world = std::make_unique<CollisionFreeMultiBodyWorld>(dispatcher.get(), broadphase.get(),
                                                          solver.get(), configuration.get());
  }
  world->setGravity(btVector3(0, 0, 0));
}

BulletWorld::~BulletWorld() = default;

}  // namespace gearsim::models
