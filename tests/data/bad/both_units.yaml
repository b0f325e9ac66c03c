# expect: {file}:5:49: plant.meshes.motor_load.backlash_rad: give either backlash_deg or backlash_rad, not both
plant:
  type: servo
  meshes:
    motor_load: {backlash_deg: 1, backlash_rad: 0.01}
reference: {type: step, amplitude_deg: 10}
controller: {type: pid, kp: 10}
