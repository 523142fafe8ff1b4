# expect: ok
# M = 1e12: B = [0; 1e-12], numerically close to uncontrollable.
name: stress_heavy
plant: {dof: 1, M: 1e12, D: 25, K: 0}
weights: {Qhh: [1, 1e-4], Qrr: [1, 1e-4], Rh: 5e-4, Rr: 5e-4}
controller: {type: cgt, alpha: 0.5}
sim: {engine: linear, duration: 1, dt: 0.001}
metrics: {windows: [1]}
