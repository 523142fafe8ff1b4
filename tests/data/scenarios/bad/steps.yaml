# expect: 3:13 at most 1e8
sim:
  duration: 1000
  dt: 1e-6
