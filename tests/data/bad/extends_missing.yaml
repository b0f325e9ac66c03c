# expect: {file}:2:10: extends: cannot open 'tests/data/bad/no_such_scene.yaml'
extends: no_such_scene.yaml
plant: {type: servo}
