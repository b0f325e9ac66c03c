# expect: {file}:5:34: plant.meshes.motor_load.tooth_friction: only the teeth law has tooth flanks; this mesh has law dead_zone or elastic (their contact takes stiffness_Nm_per_rad and damping_Nm_s_per_rad)
extends: ../../../scenes/servo_pid.yaml
plant:
  meshes:
    motor_load: {tooth_friction: 0.1}
