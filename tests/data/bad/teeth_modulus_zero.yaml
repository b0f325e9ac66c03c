# expect: {file}:5:32: plant.gears.load.youngs_modulus_GPa: must be in [0.1, 1000], got 0
extends: ../../../scenes/servo_pid_teeth.yaml
plant:
  gears:
    load: {youngs_modulus_GPa: 0}
  meshes:
    motor_load: {tooth_stiffness: iso6336}
