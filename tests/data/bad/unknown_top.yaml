# expect: {file}:5:1: controler: unknown key; expected one of controller, disturbance, metrics, name, plant, reference, render, simulation
plant: {type: servo}
reference: {type: step, amplitude_deg: 10}
controller: {type: pid, kp: 10}
controler: {type: pid}
