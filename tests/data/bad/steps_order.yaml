# expect: {file}:7:16: reference.steps[1].time_s: must be later than the previous step's 1 s, got 0.5
plant: {type: servo}
reference:
  type: steps
  steps:
    - {time_s: 1.0, value_deg: 10}
    - {time_s: 0.5, value_deg: 20}
controller: {type: pid, kp: 10}
