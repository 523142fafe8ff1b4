# expect: ok
# Cheap control: Q/R = 1e16; fast closed-loop poles.
name: stress_weights_huge
plant: {dof: 1, M: 10, D: 25, K: 0}
weights: {Qhh: [1e12, 1], Qrr: [1e12, 1], Rh: 1e-4, Rr: 1e-4}
controller: {type: cgt, alpha: 0.5}
sim: {engine: linear, duration: 0.01, dt: 0.00001}
metrics: {windows: [0.01]}
