# Li et al. 2019 (Nature Machine Intelligence), simulation 2 (docs/li2019.md): the robot
# changes its role. 1 DOF, M = 6 kg, D = 0.2 N s/m, K = 0; both partners track the multisine
# r(t) = 0.1 (sin(2 pi t/8) + sin(2 pi t/20) + sin(2 pi t/37) + sin(2 pi t/27)) with feedback on
# the tracking error only (task.feedforward: 0). The human best-responds to the robot's current
# gain; the robot estimates the human with Li's observer and re-solves its gain every step by
# the sharing rule Q_r = C(t) - Qh_est, with C = diag(120, 60) for t < 20 s, then
# diag(300, 150): the robot takes over more of the work.
#
# Weights: phrisim's NCGT players minimise alpha Qhh + Rh (human) and (1 - alpha) Qrr + Rr
# (robot). With alpha = 0.5, Qhh = 2 Q_h gives the human's own Q_h = diag(100, 50), R_h = 1;
# Qrr = 2 (C(0) - Q_h) is the robot's weight of the Nash game at t = 0 only (the sharing rule
# replaces it by C(t) - Qh_est from the first step on), R_r = 1.
name: li2019_s2
description: "Li et al. 2019 simulation 2: the sharing rule hands the work to the robot"
plant:
  dof: 1
  M: 6
  D: 0.2
  K: 0
task:
  z0: [0, 0]
  ref_h:
    kind: multisine
    terms:
      - {amplitude: 0.1, period: 8}
      - {amplitude: 0.1, period: 20}
      - {amplitude: 0.1, period: 37}
      - {amplitude: 0.1, period: 27}
  ref_r:
    kind: multisine
    terms:
      - {amplitude: 0.1, period: 8}
      - {amplitude: 0.1, period: 20}
      - {amplitude: 0.1, period: 37}
      - {amplitude: 0.1, period: 27}
  feedforward: 0
weights:
  Qhh: [200, 100]    # 2 Q_h
  Qrr: [40, 20]      # 2 (C(0) - Q_h)
  Rh: 1
  Rr: 1
controller:
  type: ncgt
  alpha: 0.5
  sharing:
    C: [120, 60]
    C_schedule: [[20, [300, 150]]]
    update_period: 0.001
    human: best_response
    gamma: [100000, 100000]  # Li's reference code: alpha = 1e5
    observer_gain: [1, 1]    # and Gamma = I
human:
  model: ideal
sim:
  engine: linear
  duration: 40
  dt: 0.001
metrics:
  windows: [20, 40]
