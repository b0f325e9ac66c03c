# expect: {file}:3:1: reference: given with no value (null); expected a mapping of keys (leave the key out for its defaults)
plant: {type: servo}
reference:
controller: {type: pid, kp: 1}
