# expect: ok
name: stress_weights_ncgt
plant: {dof: 1, M: 10, D: 25, K: 0}
weights: {Qhh: [1e6, 1e-6], Qrr: [1e-6, 1e-6], Rh: 1e-6, Rr: 1e6}
controller: {type: ncgt, alpha: 0.5}
sim: {engine: linear, duration: 1, dt: 0.001}
metrics: {windows: [1]}
