# expect: {file}:5:3: controller.kp: missing; expected a finite number
plant: {type: servo}
reference: {type: step, amplitude_deg: 10}
controller:
  type: pid
  ki: 3
