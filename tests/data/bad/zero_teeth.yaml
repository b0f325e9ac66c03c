# expect: {file}:5:21: plant.gears.sensor.teeth: must be an integer in [6, 1000], got -3
plant:
  type: servo
  gears:
    sensor: {teeth: -3}
reference: {type: step, amplitude_deg: 10}
controller: {type: pid, kp: 10}
