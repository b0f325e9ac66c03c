# expect: {file}:5:21: metrics.specs.hunting_pp_deg: the hunting spec is the servo's (the load's cycle in its gear play); this scene's plant has no gears
extends: ../../../scenes/maglev_lead.yaml
metrics:
  specs:
    hunting_pp_deg: 0.5
