# expect: {file}:4:21: metrics.hunting_window_s: must be in [0.02, 5], got 0.01
extends: ../../../scenes/servo_pid_backlash.yaml
metrics:
  hunting_window_s: 0.01
