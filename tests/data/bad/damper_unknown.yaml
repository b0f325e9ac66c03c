# expect: {file}:5:67: plant.meshes.motor_load.damper: unknown value 'soft'; expected one of capped, linear
extends: ../../../scenes/servo_pid.yaml
plant:
  meshes:
    motor_load: {law: elastic, stiffness_Nm_per_rad: 100, damper: soft}
