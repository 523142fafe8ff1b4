# expect: ok
# Velocity-free weights: Q_gt = diag(1, 0) is singular but (A, Q_gt) detectable; z_ref from
# the pseudo-inverse (its velocity component undetermined).
name: stress_singular_qgt
plant: {dof: 1, M: 10, D: 25, K: 0}
weights: {Qhh: [1, 0], Qrr: [1, 0], Rh: 5e-4, Rr: 5e-4}
controller: {type: cgt, alpha: 0.5}
sim: {engine: linear, duration: 1, dt: 0.001}
metrics: {windows: [1]}
