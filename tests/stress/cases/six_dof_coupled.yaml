# expect: ok
# 6 DOF with full coupled M, D, K (12-state CARE).
name: stress_six_dof
plant: {dof: 6, M: [[10, 1, 0, 0, 0, 0], [1, 10, 1, 0, 0, 0], [0, 1, 10, 1, 0, 0], [0, 0, 1, 2, 0.1, 0], [0, 0, 0, 0.1, 2, 0.1], [0, 0, 0, 0, 0.1, 2]], D: 25, K: [0, 0, 0, 10, 10, 10]}
task: {z0: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0], ref_h: [1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0], ref_r: [0.5, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]}
weights: {Qhh: [1, 1, 1, 1e-2, 1e-2, 1e-2, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4], Qrr: 1, Rh: 5e-4, Rr: 5e-4}
controller: {type: ncgt, alpha: 0.5}
sim: {engine: linear, duration: 1, dt: 0.001}
metrics: {windows: [1]}
