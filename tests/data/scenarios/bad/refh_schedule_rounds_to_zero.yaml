# expect: 3:21 task.ref_h_schedule[0] time 1e-13 takes effect at t = 0
task:
  ref_h_schedule: [[1e-13, [0.6, 0]]]
