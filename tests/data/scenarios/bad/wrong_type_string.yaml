# expect: 3:13 sim.duration: expected a number
sim:
  duration: ten
