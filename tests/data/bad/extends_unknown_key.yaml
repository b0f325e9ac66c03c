# expect: {file}:5:18: plant.meshes.motor_load.backlash_dg: unknown key; expected one of backlash_deg, backlash_rad, centre_distance_error_m, centre_distance_error_mm, damper, damping_Nm_s_per_rad, law, restitution, stiffness_Nm_per_rad, tooth_damping_ratio, tooth_friction, tooth_stiffness, tooth_stiffness_N_per_mm_um
extends: ../../../scenes/servo_pid.yaml
plant:
  meshes:
    motor_load: {backlash_dg: 1}
