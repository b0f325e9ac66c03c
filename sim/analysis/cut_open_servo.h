#pragma once
// The servo with its motor-load mesh cut open: the one linear model of the two sides of the play
// that the describing function and the exact hunting map both start from, built from the same
// inertias, ratios and motor model as the Bullet plant (models/servo/gear_train.h, docs/model.md
// 1).

#include "controllers/transfer_function.h"
#include "models/servo/servo_plant.h"

namespace gearsim::sim {

/// Inputs [u, tau] (the amplifier's output in V, the mesh torque in N m acting +tau on the load
/// side and -tau on the motor side), outputs [y = theta_l, x = theta_m - theta_l], states
/// [theta_m, w_m, theta_l, w_l] (+ the armature current i when L > 0), all angles and speeds at
/// the load axis in the loop's sense. Motor side J_1 = J_m N^2 + J_motor_gear with the rotor's
/// friction b_m N^2; load side J_2 = the rest with b_l (and the model error's friction):
///   J_1 w_m' = N k_phi i - b_1 w_m - tau,   J_2 w_l' = -b_2 w_l + tau,
///   L i' = u - R i - k_phi N w_m   (L = 0: i = (u - k_phi N w_m) / R).
controllers::StateSpace CutOpenServo(const models::ServoParams& servo);

}  // namespace gearsim::sim
