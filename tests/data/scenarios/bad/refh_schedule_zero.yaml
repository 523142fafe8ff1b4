# expect: 3:21 task.ref_h_schedule[0] time must be > 0 (got 0)
task:
  ref_h_schedule: [[0, [0.6, 0]]]
