# expect: {file}:4:13: controller.again: an alias that refers to a node containing it (a cycle)
plant: {type: servo}
reference: {type: step, amplitude_deg: 10}
controller: &loop {type: pid, kp: 10, again: *loop}
