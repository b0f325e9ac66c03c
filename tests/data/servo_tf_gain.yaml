# servo_pid.yaml with a proportional transfer-function controller whose gain a sweep can vary, of
# either sign (a negative gain is positive feedback: the loop runs away), for tests/sim/batch.
extends: ../../scenes/servo_pid.yaml
controller:
  type: transfer_function
  tf: {gain: 14.58}
