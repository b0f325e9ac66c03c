# expect: {file}:6:17: controller.tf.num[1]: expected a finite number, got 'fast'
plant: {type: maglev}
reference: {type: step, amplitude_mm: 0.01}
controller:
  type: transfer_function
  tf: {num: [1, fast], den: [1, 1]}
