# expect: {file}:2:10: extends: 'tests/data/bad/no_such_scene.yaml' cannot be opened
extends: no_such_scene.yaml
plant: {type: servo}
