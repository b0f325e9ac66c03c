# expect: {file}:4:21: simulation.control_period_s: must be an integer multiple of physics_step_s = 0.0001, got 0.00015
simulation:
  physics_step_s: 1.0e-4
  control_period_s: 1.5e-4
plant: {type: servo}
reference: {type: step, amplitude_deg: 10}
controller: {type: pid, kp: 10}
