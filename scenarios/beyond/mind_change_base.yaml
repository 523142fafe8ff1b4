# "A human that changes its mind mid-task" (docs/beyond-the-paper.md), phase 1 of 2.
# The paper's 1-DOF plant and weights. Until t = 3 s the human agrees with the robot (both aim
# at 0.3 m); at t = 3 s the human's target moves to 0.6 m. The loader has no key for a moving
# human target yet, so the run is made of two phases (scripts/plot_beyond.py does it):
#   phase 1: this file as it is (0..3 s);
#   phase 2: --set task.ref_h=[0.6,0] --set task.z0=<final_state of phase 1>
#            --set controller.alpha=<alpha_final of phase 1> --set sim.duration=5
#            --set metrics.windows=[5]
# which is exact for the ideal human: its effort depends only on the state and the gains, the
# force law's alpha only on alpha and the previous effort, and both are carried over.
name: mind_change_base
description: "human agrees (0.3 m) then changes its mind (0.6 m at t = 3 s)"
plant: {dof: 1, M: 10, D: 25, K: 0}
task:
  z0: [0, 0]
  ref_h: [0.3, 0]     # phase 1; phase 2: [0.6, 0]
  ref_r: [0.3, 0]
weights: {Qhh: [1, 1e-4], Qhr: [0, 0], Qrh: [0, 0], Qrr: [1, 1e-4], Rh: 5e-4, Rr: 5e-4}
controller:
  type: cgt
  alpha: 0.2          # the robot leads at the start
human: {model: ideal}
sim: {engine: linear, duration: 3, dt: 0.001}
metrics: {windows: [3]}
