# expect: {file}:5:32: plant.meshes.motor_load.backlash_deg: must be in [0, 30], got -0.5
plant:
  type: servo
  meshes:
    motor_load: {backlash_deg: -0.5}
reference: {type: step, amplitude_deg: 10}
controller: {type: pid, kp: 10}
