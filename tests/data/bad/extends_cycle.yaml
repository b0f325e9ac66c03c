# expect: {file}:2:10: extends: more than 8 levels of extends (a cycle?)
extends: extends_cycle.yaml
