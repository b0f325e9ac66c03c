# The lab's results table for servo_feedforward.yaml: each step size with the disturbance of either
# sign (docs/model.md: +-0.2 V after the amplifier, from the step on). scripts/lab_tables.sh runs the
# three tables and writes docs/lab_tables.md.
name: lab_table_feedforward
base: ../servo_feedforward.yaml
axes:
  - {key: reference.amplitude_deg, values: [10, 50, 120]}
  - {key: disturbance.volts, values: [0.2, -0.2]}
