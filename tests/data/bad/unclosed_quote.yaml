# expect: {file}:5:7: name: a quoted value that never closes: add the closing "
# yaml-cpp reads a quote left open at the end of a file as a value running to its end.
plant: {type: servo}
reference: {type: step, amplitude_deg: 10}
name: "open
controller: {type: pid, kp: 10}
