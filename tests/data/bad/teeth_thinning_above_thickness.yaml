# expect: {file}:7:26: plant.gears.motor.thinning_mm: must be in [0, 0.7854) mm (the tooth's thickness), got 2 mm
# A thinning cannot take more than the whole tooth: the check on the wheel points at the key as
# written, though the wheel's check runs after the whole train is read.
extends: ../../../scenes/servo_pid_teeth.yaml
plant:
  gears:
    motor: {thinning_mm: 2}
