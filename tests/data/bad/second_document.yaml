# expect: {file}:5:1: (document): a second YAML document starts here (after '---', or text the first cannot hold, such as a stray ','); give one document
plant: {type: servo}
reference: {type: step, amplitude_deg: 10}
controller: {type: pid, kp: 10}
---
controller: {type: pid, kp: 1000}
