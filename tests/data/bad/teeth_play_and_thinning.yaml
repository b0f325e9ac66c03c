# expect: {file}:5:32: plant.meshes.motor_load.backlash_deg: with law teeth the play comes from the teeth: give backlash_deg or gears.motor.thinning_mm, not both
extends: ../../../scenes/servo_pid_teeth.yaml
plant:
  meshes:
    motor_load: {backlash_deg: 1}
