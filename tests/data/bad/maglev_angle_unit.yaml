# expect: {file}:3:12: reference.amplitude_mm: missing; expected the step size in mm (amplitude_mm or amplitude_m); amplitude_deg is an angle, for the servo
plant: {type: maglev}
reference: {type: step, amplitude_deg: 1}
controller: {type: transfer_function, tf: {gain: -20}}
