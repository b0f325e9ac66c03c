# expect: {file}:3:27: simulation.step_scheme: leapfrog is the servo's (its motor torque depends on the speed); the maglev runs symplectic_euler
plant: {type: maglev}
simulation: {step_scheme: leapfrog}
reference: {type: step, amplitude_mm: 1}
controller: {type: transfer_function, tf: {gain: -20}}
