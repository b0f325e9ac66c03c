# A base scene with a key given twice, for tests/data/bad/extends_duplicate_in_base.yaml.
plant: {type: servo}
reference: {type: step, amplitude_deg: 10, amplitude_deg: 20}
controller: {type: pid, kp: 10}
