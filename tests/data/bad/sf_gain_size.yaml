# expect: {file}:6:9: controller.gain: expected 2 entries, one per state (see scenes/README.md), got 3
plant: {type: servo}
reference: {type: step, amplitude_deg: 10}
controller:
  type: state_feedback
  gain: [3, 0.1, 7]
