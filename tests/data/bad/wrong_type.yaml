# expect: {file}:6:7: controller.kp: expected a finite number, got 'fast'
plant: {type: servo}
reference: {type: step, amplitude_deg: 10}
controller:
  type: pid
  kp: fast
