# expect: --set controller={type: pid, kp: 1, kp: 1000}: controller.kp: given twice in one mapping (first at --set controller={type: pid, kp: 1, kp: 1000}); give each key once
# set: controller={type: pid, kp: 1, kp: 1000}
plant: {type: servo}
reference: {type: step, amplitude_deg: 10}
controller: {type: pid, kp: 10}
