# The lab's tuned PID on the DC servo (docs/model.md, section 6).
#
# Gains: the frequency method on P(s) = N k_phi / (s (R J_eq s + N^2 k_phi^2)) in rad/V with
# t_s = 0.3 s, xi = 0.7, phase margin 65 deg, b = 4 gives w_a = 14.286 rad/s, kp = 1.62010,
# ki = 12.7355, kd = 0.0515238; the lab's manual retuning multiplies them by 9, 10 and 4.5.
# Anti-windup: Ka = 3 / (t_r ki) with t_r = 1.8 / w_a = 0.126 s and the retuned ki.
# tests/controllers/pid_design_test.cc recomputes every number below from the plant parameters.
name: servo_pid
plant:
  type: servo
  motor:
    resistance_ohm: 2.6
    inductance_H: 0.0          # the design model; 0.18e-3 is the real armature
    torque_constant_Nm_per_A: 7.67e-3
    rotor_inertia_kg_m2: 3.87e-7
  gearhead:
    ratio: 14
  gears:                       # 1:1 external train; the load gear carries the load
    motor:  {teeth: 40, module_mm: 0.5, face_width_mm: 4, mass_kg: 0.01}
    load:   {teeth: 40, module_mm: 0.5, face_width_mm: 4, mass_kg: 0.01}
    sensor: {teeth: 40, module_mm: 0.5, face_width_mm: 4, mass_kg: 0.01}
  load_inertia_kg_m2: 3.42e-5  # J_l: all wheels reflected to the load axis add up to this
  meshes:
    motor_load:  {backlash_deg: 0, law: dead_zone}
    load_sensor: {backlash_deg: 0, law: dead_zone}
  sensor:
    gain_V_per_rad: 1.6277     # 5 V per 176 deg, rounded to 5 digits (the default is 1.627721)
  amplifier:
    limit_V: 5
simulation:
  duration_s: 5
  physics_step_s: 1.0e-4
  control_period_s: 1.0e-3
reference:
  type: step
  time_s: 1.0
  amplitude_deg: 50
disturbance:
  type: constant
  volts: 0.5                   # added after the amplifier's saturation, from the step on
  start_s: 1.0
controller:
  type: pid
  kp: 14.580923635988226
  ki: 127.35525129458557
  kd: 0.23185726967737746
  derivative_filter_s: 1.0e-3
  # The lab ran this PID from Simulink's Discrete PID block, whose default difference rule is
  # forward Euler for both the filter and the integrator (docs/model.md, section 3).
  derivative_discretization: forward_euler
  integrator_discretization: forward_euler
  anti_windup: back_calculation
  back_calculation_gain: 0.18695360864586552
metrics:
  settling_band_pct: 1         # the lab's script and tables: +-1 % of r
  specs:
    settling_time_s: 0.30
    overshoot_pct: 5
