# expect: {file}:5:5: plant.motor.resistence_ohm: unknown key; expected one of friction_Nm_s_per_rad, inductance_H, resistance_ohm, rotor_inertia_kg_m2, torque_constant_Nm_per_A
plant:
  type: servo
  motor:
    resistence_ohm: 2.6
reference: {type: step, amplitude_deg: 10}
controller: {type: pid, kp: 10}
