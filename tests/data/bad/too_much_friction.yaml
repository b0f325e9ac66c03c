# expect: {file}:7:31: plant.load_friction_Nm_s_per_rad: too much friction for physics_step_s = 0.0001 (the explicit friction torque would go unstable on 3.37e-05 kg m^2); expected <= 0.337, got 2.5
# Found by the hostile corpus: 2.5 N m s/rad on the load ran 0.1 s, then the speed blew up.
plant:
  type: servo
  meshes:
    motor_load: {backlash_deg: 1}
  load_friction_Nm_s_per_rad: 2.5
reference: {type: step, amplitude_deg: 10}
controller: {type: pid, kp: 10}
