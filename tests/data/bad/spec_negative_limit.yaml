# expect: {file}:6:46: metrics.specs.settling_time_s: must be in [0, 10000000], got -0.3
plant: {type: servo}
reference: {type: step, amplitude_deg: 10}
controller: {type: pid, kp: 1}
metrics:
  specs: {overshoot_pct: 5, settling_time_s: -0.3}
