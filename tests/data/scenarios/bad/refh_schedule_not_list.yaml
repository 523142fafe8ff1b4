# expect: 3:19 task.ref_h_schedule: expected a list of [t, ref_h] pairs
task:
  ref_h_schedule: {t: 3, ref_h: [0.6, 0]}
