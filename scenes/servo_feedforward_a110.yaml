# Model error (docs/model.md): the simulated servo's a = A[1][1] is 1.1 a_nom while the controller keeps
# the gains designed on the nominal model (realized as viscous friction on the load axis, B unchanged).
name: servo_feedforward_a110
extends: servo_feedforward.yaml
plant:
  model_error:
    a_scale: 1.1
