# A base scene with a mistake, for tests/data/bad/extends_error_in_base.yaml.
plant: {type: servo}
reference: {type: step, amplitude_deg: 10}
controller:
  type: pid
  kp: fast
