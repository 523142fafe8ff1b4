# expect: 3:3 'sim.dt' has no sub-keys
sweep:
  sim.dt.x: [0.1]
