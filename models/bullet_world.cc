#include "models/bullet_world.h"

namespace gearsim::models {

namespace {

// Bullet's default pools hold 4096 contact manifolds and 4096 collision algorithms, built up front
// (7 M instructions, three quarters of a short run's start-up). A gear train has at most a few
// dozen of either; past a pool's end Bullet takes the next one from the heap, so the size changes
// where memory comes from, never a result.
btDefaultCollisionConstructionInfo SmallPools() {
  btDefaultCollisionConstructionInfo info;
  info.m_defaultMaxPersistentManifoldPoolSize = 64;
  info.m_defaultMaxCollisionAlgorithmPoolSize = 64;
  return info;
}

}  // namespace

BulletWorld::BulletWorld(bool detect_collisions)
    : configuration(std::make_unique<btDefaultCollisionConfiguration>(SmallPools())),
      dispatcher(std::make_unique<btCollisionDispatcher>(configuration.get())),
      broadphase(std::make_unique<btDbvtBroadphase>()) {
  if (detect_collisions) {
    solver = std::make_unique<btMultiBodyConstraintSolver>();
    auto contacts = std::make_unique<ContactMultiBodyWorld>(dispatcher.get(), broadphase.get(),
                                                            solver.get(), configuration.get());
    contact_world = contacts.get();
    world = std::move(contacts);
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
