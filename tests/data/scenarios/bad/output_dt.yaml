# expect: 4:14 whole multiple of sim.dt
sim:
  dt: 0.001
  output_dt: 0.0015
