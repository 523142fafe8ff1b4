# expect: ok
# Every weight 1e-12 (the gains do not depend on a common scale of Q and R).
name: stress_weights_tiny
plant: {dof: 1, M: 10, D: 25, K: 0}
weights: {Qhh: [1e-12, 1e-16], Qrr: [1e-12, 1e-16], Rh: 5e-16, Rr: 5e-16}
controller: {type: lqr, alpha: 0.5}
sim: {engine: linear, duration: 1, dt: 0.001}
metrics: {windows: [1]}
