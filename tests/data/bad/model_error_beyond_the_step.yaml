# expect: {file}:4:26: plant.model_error.a_scale: must be in [1, 76.99] with physics_step_s = 0.0001: beyond, the load friction it adds is more than one physics step can integrate (b dt / J <= 1, docs/model.md section 4); got 100
extends: ../../../scenes/servo_pid_backlash.yaml
plant:
  model_error: {a_scale: 100}
