# "A human that changes its mind mid-task" (docs/beyond-the-paper.md).
# The paper's 1-DOF plant and weights. Until t = 3 s the human agrees with the robot (both aim
# at 0.3 m); at t = 3 s the human's target moves to 0.6 m (task.ref_h_schedule: complete
# information, the robot knows the new target at once); the robot's stays at 0.3 m.
name: mind_change_base
description: "human agrees (0.3 m) then changes its mind (0.6 m at t = 3 s)"
plant: {dof: 1, M: 10, D: 25, K: 0}
task:
  z0: [0, 0]
  ref_h: [0.3, 0]                       # until t = 3 s
  ref_h_schedule: [[3.0, [0.6, 0]]]     # from t = 3 s on
  ref_r: [0.3, 0]
weights: {Qhh: [1, 1e-4], Qhr: [0, 0], Qrh: [0, 0], Qrr: [1, 1e-4], Rh: 5e-4, Rr: 5e-4}
controller:
  type: cgt
  alpha: 0.2          # the robot leads at the start
human: {model: ideal}
sim: {engine: linear, duration: 8, dt: 0.001}
metrics: {windows: [3, 8]}             # before the change, and the whole run
