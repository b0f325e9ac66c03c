# expect: {file}:5:17: render.eye_m: expected [x, y, z] in m, got 2 numbers
plant: {type: servo}
reference: {type: step, amplitude_deg: 10}
controller: {type: pid, kp: 10}
render: {eye_m: [0, 0.1]}
