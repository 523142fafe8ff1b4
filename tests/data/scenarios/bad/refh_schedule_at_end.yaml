# expect: 4:21 task.ref_h_schedule[0] time must be at most sim.duration - sim.dt = 7.999 (got 8;
sim: {duration: 8, dt: 0.001}
task:
  ref_h_schedule: [[8, [0.6, 0]]]
