# The lab's tuned PID (servo_pid.yaml) with 1 deg of play in the motor-load mesh: dead-zone
# contact with restitution 0.
extends: servo_pid.yaml
name: servo_pid_backlash
plant:
  meshes:
    motor_load: {backlash_deg: 1, law: dead_zone, restitution: 0}
