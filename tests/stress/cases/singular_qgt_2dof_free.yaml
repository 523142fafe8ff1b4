# expect: refused
# 2 DOF, the second axis unweighted and free (K = 0): undetectable.
name: stress_singular_qgt_2dof_free
plant: {dof: 2, M: [10, 5], D: [25, 10], K: 0}
task: {z0: [0, 0, 0, 0], ref_h: [1, 1, 0, 0], ref_r: [0.5, 0.5, 0, 0]}
weights: {Qhh: [1, 0, 1e-4, 0], Qrr: [1, 0, 1e-4, 0], Rh: 5e-4, Rr: 5e-4}
controller: {type: cgt, alpha: 0.5}
sim: {engine: linear, duration: 1, dt: 0.001}
metrics: {windows: [1]}
