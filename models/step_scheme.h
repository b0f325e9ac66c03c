#pragma once
// How a plant's own torques meet the engine's step (docs/model.md, section 7a).

namespace gearsim::models {

/// Bullet's multibody step is symplectic Euler: the speed first, then the angle from the new speed.
///   kSymplecticEuler: Bullet's speeds are the speeds at the step's start, and a torque is taken
///     from them and the input there; first order.
///   kLeapfrog: Bullet's speeds are read as half-step values, w_k = w(t_k - dt/2): a speed at an
///     instant is extrapolated there from the last two, and a torque is the mean over the half
///     steps on either side of the instant; second order, at the same cost.
enum class StepScheme { kSymplecticEuler, kLeapfrog };

}  // namespace gearsim::models
