# expect: 6:8 task.ref_h_schedule[1] takes effect at the same step as entry 0 (t = 3.001
sim: {duration: 8, dt: 0.001}
task:
  ref_h_schedule:
    - [3.0001, [0.6, 0]]
    - [3.0004, [0.9, 0]]
