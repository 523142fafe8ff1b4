# expect: ?:? invalid YAML
plant: [1, 2
sim: 3
