# expect: either
# 2 DOF with a nearly singular mass matrix (condition ~4e12): solvable in exact arithmetic,
# but every CARE method loses the stabilising check in double precision, so a refusal with the
# reason is as right as a verified solution.
name: stress_nearly_singular_mass
plant: {dof: 2, M: [[1, 1], [1, 1.000000000001]], D: 25, K: 0}
task: {z0: [0, 0, 0, 0], ref_h: [1, 0, 0, 0], ref_r: [0.5, 0, 0, 0]}
weights: {Qhh: [1, 1, 1e-4, 1e-4], Qrr: [1, 1, 1e-4, 1e-4], Rh: 5e-4, Rr: 5e-4}
controller: {type: cgt, alpha: 0.5}
sim: {engine: linear, duration: 1, dt: 0.001}
metrics: {windows: [1]}
