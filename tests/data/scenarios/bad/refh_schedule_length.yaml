# expect: 3:26 task.ref_h_schedule[0] ref_h has 3 entries (expected 2: 2 * plant.dof = 2)
task:
  ref_h_schedule: [[3.0, [0.6, 0, 0]]]
