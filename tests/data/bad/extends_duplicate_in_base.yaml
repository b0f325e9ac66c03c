# expect: tests/data/extends_base_with_duplicate.yaml:3:44: reference.amplitude_deg: given twice in one mapping (first at tests/data/extends_base_with_duplicate.yaml:3:25); give each key once
extends: ../extends_base_with_duplicate.yaml
controller: {kp: 5}
