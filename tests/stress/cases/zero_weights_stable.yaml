# expect: ok
# A stable plant with no state weight: the stabilising solution is P = 0, K = 0 (no effort).
name: stress_zero_weights_stable
plant: {dof: 1, M: 1, D: 2, K: 100}
weights: {Qhh: 0, Qrr: 0, Rh: 1, Rr: 1}
controller: {type: cgt, alpha: 0.5}
sim: {engine: linear, duration: 1, dt: 0.001}
metrics: {windows: [1]}
