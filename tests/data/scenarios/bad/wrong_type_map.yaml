# expect: 3:13 sim.duration: expected a number, got a map
sim:
  duration: {a: 1}
