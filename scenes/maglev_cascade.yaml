# Magnetic levitation in cascade (docs/model.md): inner lead C1 on the gap, outer C2 with an integrator,
#   v = C1 (C2 (r - y) - y),   C1 = -20 (1 + 0.05 s) / (1 + 0.002 s),
#   C2 = 4200 (1 + s/60)^2 / (s (1 + s/3300)^2).
# A 5 um step of the gap reference at 0.1 s; 0.2 s in all; controller at 0.1 ms (Tustin).
# The step is small on purpose: C1 C2 answer a step with a kick of about -500 V per mm, so with
# the coil driver's 0..12 V a step of a few mm saturates it for the whole run (try
# --set reference.amplitude_mm=2); 5 um is the largest that keeps v above the 0 V rail, so this
# run shows the linear design (10 um already clips for 0.7 ms).
# Variants by override (quote them for the shell), e.g.
#   --set 'disturbance={type: constant, volts: 0.5, start_s: 0.12}'  (C2's integrator: zero error)
#   --set 'disturbance={type: sine, volts: 0.6, frequency_Hz: 50, start_s: 0}'
#       --set simulation.duration_s=0.5 --set metrics.late_window_s=0.2
#   --set 'plant.sensor={noise: sine, level_mm: 0.01, frequency_Hz: 1500}'
#   --set 'plant.sensor={noise: band_limited, level_mm: 0.01, cutoff_Hz: 1500}'
name: maglev_cascade
plant:
  type: maglev
simulation:
  duration_s: 0.2
  physics_step_s: 1.0e-5
  control_period_s: 1.0e-4
reference: {type: step, time_s: 0.1, amplitude_mm: 0.005}
controller:
  type: cascade
  inner: {gain: -20, zeros_rad_s: [20], poles_rad_s: [500]}
  outer: {gain: 4200, zeros_rad_s: [60, 60], integrators: 1, poles_rad_s: [3300, 3300]}
  discretization: tustin
metrics:
  settling_band_pct: 2
  steady_state_window_s: 0.02
  specs:                       # the design specs of docs/model.md, section 6, for the cascade
    overshoot_pct: 37
    settling_time_s: 0.030
    disturbance_attenuation: 1.0e-3  # m of gap per V of an input sine below 50 Hz
    disturbance_below_Hz: 50
    noise_attenuation: 1.0e-5        # of sensor noise above 1.5 kHz
    noise_above_Hz: 1500
