# expect: ok
# The human weights nothing (Q_h = 0) on a free mass: the human's own LQR has no stabilising
# solution, but a Nash equilibrium exists -- K_h = 0 (a player with no cost does not act) and
# the robot's LQR gain. phrisim finds it; the test verifies both best responses.
name: stress_ncgt_one_undetectable
plant: {dof: 1, M: 10, D: 0, K: 0}
weights: {Qhh: 0, Qrh: 0, Qrr: [1, 1e-4], Rh: 5e-4, Rr: 5e-4}
controller: {type: ncgt, alpha: 0.5}
sim: {engine: linear, duration: 1, dt: 0.001}
metrics: {windows: [1]}
