# expect: ok
# Open-loop eigenvalues about -1e3 and -1e6 (K/M = 1e9, D/M = 1e6).
name: stress_stiff
plant: {dof: 1, M: 1e-3, D: 1e3, K: 1e6}
weights: {Qhh: [1, 1e-4], Qrr: [1, 1e-4], Rh: 5e-4, Rr: 5e-4}
controller: {type: cgt, alpha: 0.5}
sim: {engine: linear, duration: 1, dt: 0.001}
metrics: {windows: [1]}
