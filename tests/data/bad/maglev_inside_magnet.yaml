# expect: {file}:4:21: plant.initial.gap_mm: the ball must start between the magnet face and the floor, 0 < h < 563.4 mm; got h = -5 mm (h_eq = 316.2 mm)
plant:
  type: maglev
  initial: {gap_mm: -5}
reference: {type: step, amplitude_mm: 0.01}
controller: {type: transfer_function, tf: {gain: -20, zeros_rad_s: [20], poles_rad_s: [500]}}
