# expect: {file}:9:21: controller.estimator.type: a filtered derivative needs x = [y / C0, its rate] (the servo's model); use an observer
plant: {type: maglev}
simulation: {physics_step_s: 1.0e-5, control_period_s: 1.0e-4, duration_s: 0.1}
reference: {type: step, time_s: 0.02, amplitude_mm: 0.01}
metrics: {steady_state_window_s: 0.02}
controller:
  type: state_feedback
  design: {settling_time_s: 0.05}
  estimator: {type: filtered_derivative}
