#pragma once
// The linear model a scene's state-feedback controller is designed on, in loop units.

#include "controllers/transfer_function.h"
#include "models/maglev/maglev_ball.h"
#include "models/servo/servo_plant.h"

namespace gearsim::sim {

/// Servo: x = [theta_l (rad), w_l (rad/s)], y = theta_l (C = [1, 0]; the loop compares load
/// angles, the sensor volts divided by K_T). Maglev: x = [h - h_eq (m), h' (m/s), i - i_eq (A)],
/// y = h - h_eq. D = 0.
controllers::StateSpace ServoLoopModel(const models::ServoParams& servo);
controllers::StateSpace MaglevLoopModel(const models::MaglevParams& maglev);

}  // namespace gearsim::sim
