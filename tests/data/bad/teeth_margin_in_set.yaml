# expect: --set plant.tooth_contact.margin_mm=0.009: plant.tooth_contact.margin_mm: must be in (0, 0.005] mm (a hundredth of the module), got 0.009 mm
# set: plant.tooth_contact.margin_mm=0.009
extends: ../../../scenes/servo_pid_teeth.yaml
