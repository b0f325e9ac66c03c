# expect: --set controler.kp=3: controler: unknown key; expected one of controller, disturbance, metrics, name, plant, reference, render, simulation
# set: controler.kp=3
extends: ../../../scenes/servo_pid.yaml
