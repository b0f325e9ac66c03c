# expect: {file}:6:30: controller.derivative_discretization: forward_euler needs derivative_filter_s > T / 2 = 0.0005 s (its pole 1 - T / tau_L inside the unit circle), got 0.0004 s
# Forward Euler's filter pole 1 - T / tau_L leaves the unit circle when tau_L <= T / 2.
extends: ../../../scenes/servo_pid.yaml
controller:
  derivative_filter_s: 0.0004
  derivative_discretization: forward_euler
