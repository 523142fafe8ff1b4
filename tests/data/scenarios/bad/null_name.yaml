# expect: 2:1 name must not be empty
name:
sim: {dt: 0.001}
