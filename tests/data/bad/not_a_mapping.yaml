# expect: {file}:2:8: plant: expected a mapping of keys, got 'servo'
plant: servo
reference: {type: step, amplitude_deg: 10}
controller: {type: pid, kp: 10}
