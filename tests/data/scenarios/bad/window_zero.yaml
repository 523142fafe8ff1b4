# expect: 3:13 (0, sim.duration]
metrics:
  windows: [0]
