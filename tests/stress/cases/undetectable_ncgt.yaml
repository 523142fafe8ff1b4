# expect: refused
name: stress_undetectable_ncgt
plant: {dof: 1, M: 10, D: 25, K: 0}
weights: {Qhh: [0, 1], Qrr: [0, 1], Rh: 5e-4, Rr: 5e-4}
controller: {type: ncgt, alpha: 0.5}
sim: {engine: linear, duration: 1, dt: 0.001}
metrics: {windows: [1]}
