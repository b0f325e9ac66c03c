# expect: {file}:3:3: plant.load_inertia_kg_m2: must exceed the motor and sensor gears reflected to the load axis (5.05e-05 kg m^2), got 3.42e-05; make those wheels lighter or use inertia_mode: per_wheel
plant:
  type: servo
  gears:
    motor: {teeth: 40, module_mm: 0.5, mass_kg: 1.0}
reference: {type: step, amplitude_deg: 10}
controller: {type: pid, kp: 10}
