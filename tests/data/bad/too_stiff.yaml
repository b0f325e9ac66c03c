# expect: {file}:5:71: plant.meshes.motor_load.stiffness_Nm_per_rad: too stiff for physics_step_s = 0.0001 (the explicit contact would go unstable); expected stiffness <= 2338 and damping <= 0.2338, got 1e+06 and 0.01
plant:
  type: servo
  meshes:
    motor_load: {backlash_deg: 1, law: elastic, stiffness_Nm_per_rad: 1.0e6, damping_Nm_s_per_rad: 0.01}
reference: {type: step, amplitude_deg: 10}
controller: {type: pid, kp: 10}
