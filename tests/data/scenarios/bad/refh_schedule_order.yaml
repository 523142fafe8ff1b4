# expect: 5:8 task.ref_h_schedule[1]: schedule times must increase strictly (got 2 after 3)
task:
  ref_h_schedule:
    - [3, [0.6, 0]]
    - [2, [0.9, 0]]
