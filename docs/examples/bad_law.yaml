# A scene with a typo in a mesh's law (README.md, "Scenarios"): the run is refused at the line.
extends: ../../scenes/servo_pid.yaml
plant:
  meshes:
    motor_load: {backlash_deg: 1, law: dead-zone}
