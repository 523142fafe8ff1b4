# expect: 5:7 task.ref_h_schedule[1]: expected a pair [t, ref_h], got a list of 3
task:
  ref_h_schedule:
    - [1, [0.6, 0]]
    - [2, 0.6, 0]
