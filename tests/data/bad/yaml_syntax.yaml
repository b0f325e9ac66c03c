# expect: {file}:3:10: YAML syntax: end of map flow not found
plant: {type: servo
reference: {type: step, amplitude_deg: 10}
