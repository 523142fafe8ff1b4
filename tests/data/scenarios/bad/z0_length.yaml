# expect: 3:7 task.z0 has 1 entries (expected 2
task:
  z0: [0]
