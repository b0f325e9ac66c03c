# expect: {file}:5:42: plant.meshes.motor_load.damper: only the elastic law has a damper law; this mesh has law dead_zone or teeth
extends: ../../../scenes/servo_pid.yaml
plant:
  meshes:
    motor_load: {law: dead_zone, damper: linear}
