# expect: ok
name: stress_stiff_lqr
plant: {dof: 1, M: 1e-3, D: 1e3, K: 1e6}
weights: {Qhh: [1, 1e-4], Qrr: [1, 1e-4], Rh: 5e-4, Rr: 5e-4}
controller: {type: lqr, alpha: 0.5}
sim: {engine: linear, duration: 1, dt: 0.001}
metrics: {windows: [1]}
