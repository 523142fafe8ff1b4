# expect: 3:7 explicit YAML tags
sim:
  dt: !!float 0.001
