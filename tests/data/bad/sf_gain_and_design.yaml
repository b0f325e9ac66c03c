# expect: {file}:7:9: controller.gain: give either design (from specs) or gain (explicit), not both
plant: {type: servo}
reference: {type: step, amplitude_deg: 10}
controller:
  type: state_feedback
  design: {settling_time_s: 0.15}
  gain: [3, 0.1]
