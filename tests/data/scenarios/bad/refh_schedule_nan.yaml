# expect: 3:32 task.ref_h_schedule[0] ref_h[1] must be a finite number (got .nan)
task:
  ref_h_schedule: [[3.0, [0.6, .nan]]]
