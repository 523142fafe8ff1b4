# expect: 3:8 out of the range
task:
  z0: [1e400, 0]
