# expect: {file}:6:1: (document): a second YAML document (after '---'); give one document
plant: {type: servo}
reference: {type: step, amplitude_deg: 10}
controller: {type: pid, kp: 10}
---
controller: {type: pid, kp: 1000}
