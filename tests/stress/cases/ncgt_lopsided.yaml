# expect: ok
# NCGT, alpha near 0: the human's weights almost vanish.
name: stress_ncgt_lopsided
plant: {dof: 1, M: 10, D: 0, K: 0}
weights: {Qhh: [1, 1e-4], Qrr: [1, 1e-4], Rh: 5e-4, Rr: 5e-4}
controller: {type: ncgt, alpha: 0.001}
sim: {engine: linear, duration: 1, dt: 0.001}
metrics: {windows: [1]}
