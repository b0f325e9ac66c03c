#pragma once
// The train's bodies and meshes by index, and the explicit torques' stability limit: shared by
// the parameters' checks (gear_train_params.cc) and the Bullet train (gear_train.cc).

#include <array>

#include "models/servo/gear_train.h"

namespace gearsim::models::train_indices {

inline constexpr int kBodies = 4;
inline constexpr int kMeshes = 3;
// Stability of the explicit elastic mesh torque in Bullet's symplectic Euler: w_n dt and
// d dt / J_reduced must stay well below the limit 2.
inline constexpr double kMaxElasticStepProduct = 1.0;

inline int Index(Body b) { return static_cast<int>(b); }
inline int Index(Mesh m) { return static_cast<int>(m); }

struct MeshEnds {
  Body driver;
  Body driven;
};
inline constexpr std::array<MeshEnds, kMeshes> kMeshEnds = {{{Body::kRotor, Body::kMotorGear},
                                                             {Body::kMotorGear, Body::kLoadGear},
                                                             {Body::kLoadGear, Body::kSensorGear}}};

}  // namespace gearsim::models::train_indices
