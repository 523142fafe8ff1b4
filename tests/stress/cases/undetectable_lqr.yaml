# expect: refused
# As above for the players' own LQRs: Q_h = alpha Qhh has no position weight.
name: stress_undetectable_lqr
plant: {dof: 1, M: 10, D: 25, K: 0}
weights: {Qhh: [0, 1], Qrr: [1, 1e-4], Rh: 5e-4, Rr: 5e-4}
controller: {type: lqr, alpha: 0.5}
sim: {engine: linear, duration: 1, dt: 0.001}
metrics: {windows: [1]}
