# expect: {file}:6:7: plant.meshes.load_sensor.backlash_mm: unknown key; expected one of backlash_deg, backlash_rad, centre_distance_error_m, centre_distance_error_mm, damper, damping_Nm_s_per_rad, law, restitution, stiffness_Nm_per_rad, tooth_damping_ratio, tooth_friction, tooth_stiffness, tooth_stiffness_N_per_mm_um
plant:
  type: servo
  meshes:
    load_sensor:
      backlash_mm: 0.1
reference: {type: step, amplitude_deg: 10}
controller: {type: pid, kp: 10}
