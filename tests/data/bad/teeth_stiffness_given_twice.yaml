# expect: {file}:5:73: plant.meshes.motor_load.tooth_stiffness_N_per_mm_um: give tooth_stiffness (rigid or iso6336) or tooth_stiffness_N_per_mm_um, not both
extends: ../../../scenes/servo_pid_teeth.yaml
plant:
  meshes:
    motor_load: {tooth_stiffness: iso6336, tooth_stiffness_N_per_mm_um: 14}
