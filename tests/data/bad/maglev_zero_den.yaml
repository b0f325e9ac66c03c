# expect: {file}:6:28: controller.inner.den: must not be zero; expected coefficients, highest power first
plant: {type: maglev}
reference: {type: step, amplitude_mm: 0.01}
controller:
  type: cascade
  inner: {num: [-20], den: [0, 0]}
  outer: {gain: 4200, zeros_rad_s: [60, 60], integrators: 1, poles_rad_s: [3300, 3300]}
