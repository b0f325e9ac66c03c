# The lab's results table for servo_pid.yaml: each step size with the disturbance of either
# sign (docs/model.md: +-0.5 V after the amplifier, from the step on). scripts/lab_tables.sh runs the
# three tables and writes docs/lab_tables.md.
name: lab_table_pid
base: ../servo_pid.yaml
axes:
  - {key: reference.amplitude_deg, values: [10, 50, 120]}
  - {key: disturbance.volts, values: [0.5, -0.5]}
