# expect: refused
# The human weights nothing and the plant is a free mass: LQR start of the human undefined
# (no stabilising LQR for Q_h = 0), so NCGT must refuse rather than report a guess.
name: stress_ncgt_one_undetectable
plant: {dof: 1, M: 10, D: 0, K: 0}
weights: {Qhh: 0, Qrh: 0, Qrr: [1, 1e-4], Rh: 5e-4, Rr: 5e-4}
controller: {type: ncgt, alpha: 0.5}
sim: {engine: linear, duration: 1, dt: 0.001}
metrics: {windows: [1]}
