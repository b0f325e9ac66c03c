# expect: {file}:5:72: plant.meshes.motor_load.centre_distance_error_mm: the driven wheel's tips would touch the driver wheel's root (centre distance 19.5 mm < 19.875 mm)
extends: ../../../scenes/servo_pid_teeth.yaml
plant:
  meshes:
    motor_load: {law: teeth, restitution: 0, centre_distance_error_mm: -0.5}
