# expect: {file}:3:40: reference.amplitude_deg: must be in [-3600, 3600], got 1e+300
plant: {type: servo}
reference: {type: step, amplitude_deg: 1e300}
controller: {type: pid, kp: 1}
