# expect: {file}:5:48: plant.meshes.motor_load.restitution: must be in [0, 1], got 1.5
plant:
  type: servo
  meshes:
    motor_load: {backlash_deg: 1, restitution: 1.5}
reference: {type: step, amplitude_deg: 10}
controller: {type: pid, kp: 10}
