# expect: ok
# Weights over 24 decades: position 1e12, velocity 1e-12, efforts 1e-12 and 1e12.
name: stress_weights_spread
plant: {dof: 1, M: 10, D: 25, K: 0}
weights: {Qhh: [1e12, 1e-12], Qrr: [1e-12, 1e-12], Rh: 1e12, Rr: 1e-12}
controller: {type: cgt, alpha: 0.5}
sim: {engine: linear, duration: 1, dt: 0.001}
metrics: {windows: [1]}
