# expect: {file}:7:65: controller.estimator.poles_im: complex observer poles must come in conjugate pairs (the same poles_re with poles_im of both signs)
plant: {type: servo}
reference: {type: step, amplitude_deg: 10}
controller:
  type: state_feedback
  design: {settling_time_s: 0.15}
  estimator: {type: observer, poles_re: [-100, -100], poles_im: [20, 30]}
