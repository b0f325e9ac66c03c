# expect: --set plant.amplifier.limit_V=-5: plant.amplifier.limit_V: must be in (0, 1000], got -5
# set: plant.amplifier.limit_V=-5
plant: {type: servo}
reference: {type: step, amplitude_deg: 10}
controller: {type: pid, kp: 10}
