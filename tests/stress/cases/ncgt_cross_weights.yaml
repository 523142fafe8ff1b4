# expect: either
# NCGT with large cross weights R_hr, R_rh (each player pays for the other's effort,
# 2000 times its own): the iteration from the LQR gains diverges and Newton does not recover, so
# phrisim refuses; a feedback Nash solution need not exist. If a future solver finds one, it is
# verified like every ok.
name: stress_ncgt_cross
plant: {dof: 1, M: 10, D: 25, K: 0}
weights: {Qhh: [1, 1e-4], Qrr: [1, 1e-4], Rh: 5e-4, Rr: 5e-4, Rhr: 1, Rrh: 1}
controller: {type: ncgt, alpha: 0.5}
sim: {engine: linear, duration: 1, dt: 0.001}
metrics: {windows: [1]}
