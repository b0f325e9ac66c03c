# expect: {file}:7:3: controller.kp: given twice in one mapping (first at {file}:6:3); give each key once
plant: {type: servo}
reference: {type: step, amplitude_deg: 10}
controller:
  type: pid
  kp: 1
  kp: 1000
