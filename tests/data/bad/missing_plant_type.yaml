# expect: {file}:3:3: plant.type: missing; expected one of servo, maglev
plant:
  motor: {resistance_ohm: 2.6}
reference: {type: step, amplitude_deg: 10}
controller: {type: pid, kp: 10}
