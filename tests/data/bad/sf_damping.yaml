# expect: {file}:6:44: controller.design.damping: must be in (0, 1), got 1.5
plant: {type: servo}
reference: {type: step, amplitude_deg: 10}
controller:
  type: integral_state_feedback
  design: {settling_time_s: 0.15, damping: 1.5}
