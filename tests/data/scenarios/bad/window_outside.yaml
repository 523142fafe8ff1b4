# expect: 3:18 (0, sim.duration]
metrics:
  windows: [3.5, 11]
