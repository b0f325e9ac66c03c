# expect: {file}:4:3: plant: a key must be plain text, not a list, a mapping or nothing
plant:
  type: servo
  [motor, gears]: 1
reference: {type: step, amplitude_deg: 10}
controller: {type: pid, kp: 10}
