# expect: 3:21 task.ref_h_schedule[0] time: expected a number, got the quoted string "3"
task:
  ref_h_schedule: [["3", [0.6, 0]]]
