# Integral state feedback on the DC servo (docs/model.md, section 3): u = -K_I x_I - K x^ with
# x_I' = y - r. The augmented state [x_I, theta_l, w_l] gets the poles -2 sigma +- j w_d and
# -3 sigma (sigma = 3 / 0.15 s = 20 1/s, w_d = sigma sqrt(1 - 0.6^2) / 0.6 = 26.67 rad/s), so a
# constant d and a model error leave no steady-state error. Observer 5 times faster than the two
# slowest closed-loop poles; clamp anti-windup holds x_I while the amplifier saturates.
name: servo_integral
extends: servo_feedforward.yaml
controller:
  type: integral_state_feedback
  design:
    settling_time_s: 0.15
    damping: 0.6
  estimator:
    type: observer
    speedup: 5
