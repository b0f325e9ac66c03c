# expect: {file}:3:1: plant: given with no value (null); expected a mapping of keys (leave the key out for its defaults)
extends: ../../../scenes/servo_pid.yaml
plant:
