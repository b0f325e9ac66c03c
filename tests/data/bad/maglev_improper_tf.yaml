# expect: {file}:6:13: controller.tf.num: improper transfer function (numerator degree 2 > denominator degree 1); a controller must be proper
plant: {type: maglev}
reference: {type: step, amplitude_mm: 0.01}
controller:
  type: transfer_function
  tf: {num: [1, 0, 0], den: [1, 1]}
