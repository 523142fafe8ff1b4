# expect: ok
# Undamped spring, weighted state: controllable and observable, a stabilising solution exists.
name: stress_marginal_undamped
plant: {dof: 1, M: 1, D: 0, K: 100}
weights: {Qhh: [1, 1e-4], Qrr: [1, 1e-4], Rh: 5e-4, Rr: 5e-4}
controller: {type: cgt, alpha: 0.5}
sim: {engine: linear, duration: 1, dt: 0.001}
metrics: {windows: [1]}
