# Both players learning each other in Li et al. 2019's tracking task (scenarios/li2019/s1.yaml:
# M = 0.05 kg, D = 0.5 N s/m, both track r(t) = 0.5 sin(2 pi 0.2 t) with feedback on the
# tracking error only, NCGT alpha 0.5 with Q_h = diag(10, 0.4), Q_r = diag(15, 0.6), R = 1).
# Neither is told the other's law: the robot estimates the human's (controller.human_model,
# rls on the tracking error, `law: tracking`) and best-responds to it every 10 ms; the human
# estimates the robot's (human.belief, the same) and best-responds every 10 ms. Each starts
# from the LQR gain of its own weights as its guess of the partner's. The moving reference
# keeps the data exciting, and the mutual best responses reach the Nash gains (to 1e-4 by
# 12 s; docs/estimation.md; tests/estimation: the coupled Riccati solve). Uniform forgetting
# (directional: false): the partner's gain moves, and directional forgetting keeps the
# early gains' information in the directions the sine excites least (7 % off at 12 s).
name: both_estimating_tracking
description: "both players estimate each other in Li et al.'s tracking task (Nash reached)"
plant: {dof: 1, M: 0.05, D: 0.5, K: 0}
task:
  z0: [0, 0]
  ref_h: {kind: sine, amplitude: 0.5, frequency: 0.2}
  ref_r: {kind: sine, amplitude: 0.5, frequency: 0.2}
  feedforward: 0
weights: {Qhh: [20, 0.8], Qrr: [30, 1.2], Rh: 1, Rr: 1}
controller:
  type: ncgt
  alpha: 0.5
  human_model:
    source: estimated
    estimator: {kind: rls, law: tracking, directional: false}
    update_period: 0.01
human:
  model: ideal
  belief:
    source: estimated
    estimator: {kind: rls, law: tracking, directional: false}
    update_period: 0.01
sim: {engine: linear, duration: 12, dt: 0.001}
metrics: {windows: [12]}
