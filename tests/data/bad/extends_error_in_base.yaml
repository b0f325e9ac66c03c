# expect: tests/data/extends_base_with_bad_gain.yaml:6:7: controller.kp: expected a finite number, got 'fast'
extends: ../extends_base_with_bad_gain.yaml
plant:
  meshes:
    motor_load: {backlash_deg: 1}
