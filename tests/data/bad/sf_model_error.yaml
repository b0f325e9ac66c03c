# expect: {file}:4:26: plant.model_error.a_scale: must be in [1, 100] (below, the friction it stands for would be negative), got 0.5
plant:
  type: servo
  model_error: {a_scale: 0.5}
reference: {type: step, amplitude_deg: 10}
controller: {type: pid, kp: 10}
