# expect: 4:47 task.ref_h_schedule[0] ref_h has 1 entries
task: {ref_h: [0.3, 0]}
sweep:
  task.ref_h_schedule: [[[3, [0.6, 0]]], [[3, [0.6]]]]
