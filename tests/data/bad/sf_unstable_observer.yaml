# expect: {file}:7:41: controller.estimator.poles_re: every observer pole must have a negative real part, got 50+0j
plant: {type: servo}
reference: {type: step, amplitude_deg: 10}
controller:
  type: state_feedback
  design: {settling_time_s: 0.15}
  estimator: {type: observer, poles_re: [-100, 50], poles_im: [0, 0]}
