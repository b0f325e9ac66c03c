# The lab's tuned PID (servo_pid.yaml) with geometric tooth contact in the motor-load mesh: the
# involute teeth of both wheels collide in Bullet. The motor gear's teeth are thinned by 0.17 mm
# at the reference circle, which with the nominal centre distance gives about 1 deg of play at
# the load gear (gearsim prints the computed and the measured play).
extends: servo_pid.yaml
name: servo_pid_teeth
plant:
  gears:
    motor: {thinning_mm: 0.17}
  meshes:
    motor_load: {law: teeth, restitution: 0}
