# expect: --set plant.meshes.motor_load={backlash_deg: 1, law: elastic}: plant.meshes.motor_load.stiffness_Nm_per_rad: missing; expected a finite number
# set: plant.meshes.motor_load={backlash_deg: 1, law: elastic}
extends: ../../../scenes/servo_pid.yaml
