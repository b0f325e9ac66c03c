# expect: {file}:10:21: metrics.specs.noise_above_Hz: must be in (0, 5000), got 6000
plant: {type: maglev}
simulation: {duration_s: 0.2, physics_step_s: 1.0e-5, control_period_s: 1.0e-4}
reference: {type: step, amplitude_mm: 0.005}
controller: {type: pid, kp: -20}
metrics:
  steady_state_window_s: 0.02
  specs:
    noise_attenuation: 1.0e-5
    noise_above_Hz: 6000
