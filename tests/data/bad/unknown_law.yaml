# expect: {file}:5:40: plant.meshes.motor_load.law: unknown value 'dead-zone'; expected one of dead_zone, elastic, teeth
plant:
  type: servo
  meshes:
    motor_load: {backlash_deg: 1, law: dead-zone}
reference: {type: step, amplitude_deg: 10}
controller: {type: pid, kp: 10}
