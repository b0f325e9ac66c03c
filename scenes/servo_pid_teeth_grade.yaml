# The lab's PID on real gears: the motor-load mesh of servo_pid_teeth.yaml with wheels cut to ISO
# 1328-1 class 7 (runout and seeded pitch deviations from the standard's formulas for m = 0.5 mm,
# d = 20 mm), compliant teeth of ISO 6336-1's stiffness, and lubricated steel flanks (mu 0.05).
# gearsim prints the play's range along the load gear's revolution and the mesh's stiffness;
# `gearsim analyze` adds the loaded transmission error and the efficiency (docs/model.md, 4a).
extends: servo_pid_teeth.yaml
name: servo_pid_teeth_grade
plant:
  gears:
    motor: {accuracy_grade: 7, error_seed: 3}
    load: {accuracy_grade: 7, error_seed: 4, runout_phase_deg: 90}
  meshes:
    motor_load: {tooth_stiffness: iso6336, tooth_friction: 0.05}
