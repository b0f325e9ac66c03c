# expect: {file}:5:57: plant.meshes.motor_load.restitution: must be 0 for compliant teeth, whose impacts follow from their stiffness and tooth_damping_ratio; got 0.5
extends: ../../../scenes/servo_pid_teeth.yaml
plant:
  meshes:
    motor_load: {tooth_stiffness: iso6336, restitution: 0.5}
