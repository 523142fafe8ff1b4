# expect: 3:13 whole number of sim.dt steps
sim:
  duration: 1.0005
  dt: 0.001
