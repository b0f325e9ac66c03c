# expect: {file}:5:18: render.camera: unknown value 'side'; expected one of front, top, iso
plant: {type: servo}
reference: {type: step, amplitude_deg: 10}
controller: {type: pid, kp: 10}
render: {camera: side}
