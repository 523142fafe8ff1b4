# expect: 3:7 sim.dt must be > 0
sim:
  dt: 0
