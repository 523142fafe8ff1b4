# Li, Carboni, Gonzalez, Campolo, Burdet, "Differential game theory for versatile physical
# human-robot interaction", Nature Machine Intelligence 2019: simulation 1 (docs/li2019.md).
# 1 DOF, M = 0.05 kg, D = 0.5 N s/m, K = 0 (A = [[0, 1], [0, -10]], B = [0; 20]); both
# partners track r(t) = 0.5 sin(2 pi 0.2 t) with feedback on the tracking error only (Li's law,
# task.feedforward: 0). The human plays the Nash gain of (Q_h, C - Q_h) throughout; the robot
# estimates it with Li's observer and re-solves its gain every step by the sharing rule
# Q_r = C - Qh_est.
#
# Weights: phrisim's NCGT players minimise alpha Qhh + Rh (human) and (1 - alpha) Qrr + Rr
# (robot). With alpha = 0.5, Qhh = 2 Q_h and Qrr = 2 (C - Q_h) give the paper's own costs:
# Q_h = diag(10, 0.4), Q_r = C - Q_h = diag(15, 0.6), R_h = R_r = 1; C = diag(25, 1).
name: li2019_s1
description: "Li et al. 2019 simulation 1: the robot's observer learns the human's Nash gain"
plant:
  dof: 1
  M: 0.05
  D: 0.5
  K: 0
task:
  z0: [0, 0]
  ref_h: {kind: sine, amplitude: 0.5, frequency: 0.2}
  ref_r: {kind: sine, amplitude: 0.5, frequency: 0.2}
  feedforward: 0
weights:
  Qhh: [20, 0.8]     # 2 Q_h
  Qrr: [30, 1.2]     # 2 (C - Q_h)
  Rh: 1
  Rr: 1
controller:
  type: ncgt
  alpha: 0.5
  sharing:
    C: [25, 1]
    update_period: 0.001
    human: nash
    gamma: [20, 8]          # Li's adaptation gain 2 diag(10, 4)
    observer_gain: [2, 2]   # Li's Gamma = diag(2, 2)
human:
  model: ideal
sim:
  engine: linear
  duration: 12
  dt: 0.001
metrics:
  windows: [12]
