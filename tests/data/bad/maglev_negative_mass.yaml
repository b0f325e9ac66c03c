# expect: {file}:4:12: plant.mass_kg: must be in [0.001, 10], got -0.2
plant:
  type: maglev
  mass_kg: -0.2
reference: {type: step, amplitude_mm: 0.01}
controller: {type: transfer_function, tf: {gain: -20}}
