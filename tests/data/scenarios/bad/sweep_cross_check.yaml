# expect: 3:21 (0, sim.duration] = (0, 5]
sim: {duration: 10}
metrics: {windows: [8]}
sweep:
  sim.duration: [10, 5]
