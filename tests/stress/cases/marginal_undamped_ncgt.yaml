# expect: ok
name: stress_marginal_undamped_ncgt
plant: {dof: 1, M: 1, D: 0, K: 100}
weights: {Qhh: [1, 1e-4], Qrr: [1, 1e-4], Rh: 5e-4, Rr: 5e-4}
controller: {type: ncgt, alpha: 0.5}
sim: {engine: linear, duration: 1, dt: 0.001}
metrics: {windows: [1]}
