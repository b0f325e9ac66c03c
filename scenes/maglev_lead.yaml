# Magnetic levitation (docs/model.md, section 2) held by the inner lead network alone:
#   C1(s) = -20 (1 + 0.05 s) / (1 + 0.002 s)   on the gap error r - y, y = h - h_eq in m, u in V.
# The ball starts 2 mm below the operating point h_eq = 316.2 mm and C1 brings it back (C1 has no
# integrator, so a small offset remains).
name: maglev_lead
plant:
  type: maglev
  initial: {offset_mm: 2}
simulation:
  duration_s: 2.0
  physics_step_s: 1.0e-5
  control_period_s: 1.0e-4
reference: {type: step, time_s: 0, amplitude_mm: 0}
controller:
  type: transfer_function
  tf: {gain: -20, zeros_rad_s: [20], poles_rad_s: [500]}
  discretization: tustin
metrics:
  settling_band_mm: 0.1
