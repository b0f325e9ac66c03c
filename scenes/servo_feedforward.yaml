# State feedback with feedforward on the DC servo (docs/model.md, section 3): u = -K x^ + Nbar r.
#
# K places the dominant poles from t_s = 0.15 s and xi = 0.6 (sigma = 3 / t_s = 20 1/s,
# p = -20 +- j 26.67) on the nominal linear model; Nbar = 1 / (-C (A - B K)^-1 B) gives unit DC
# gain from r to theta_l. The velocity comes from a Luenberger observer 5 times faster than the
# loop. The lab's specs: t_s <= 0.15 s to within +-5 % of r, overshoot <= 10 %; d = 0.2 V after
# the amplifier. Feedforward has no integral action: under d it keeps a steady-state error
# y_ss = alpha r + beta d that `gearsim analyze` predicts.
name: servo_feedforward
extends: servo_pid.yaml
disturbance:
  type: constant
  volts: 0.2
  start_s: 1.0
controller:
  type: state_feedback
  design:
    settling_time_s: 0.15
    damping: 0.6
  estimator:
    type: observer
    speedup: 5
metrics:
  settling_band_pct: 5
  specs:
    settling_time_s: 0.15
    overshoot_pct: 10
