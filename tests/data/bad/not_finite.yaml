# expect: {file}:4:29: controller.kp: expected a finite number, got '.nan'
plant: {type: servo}
reference: {type: step, amplitude_deg: 10}
controller: {type: pid, kp: .nan}
