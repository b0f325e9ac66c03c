# expect: {file}:4:49: (text): byte 0xE9 is not UTF-8 text (invalid UTF-8 or a control character)
name: servo
plant: {type: servo}
reference: {type: step, amplitude_deg: 10} # café
controller: {type: pid, kp: 10}
