# expect: refused
# Free mass (K = 0) and no player weights position: the position mode (eigenvalue 0) is
# unobservable from Q_gt, so no stabilising CARE solution exists.
name: stress_undetectable
plant: {dof: 1, M: 10, D: 25, K: 0}
weights: {Qhh: [0, 1], Qrr: [0, 1], Rh: 5e-4, Rr: 5e-4}
controller: {type: cgt, alpha: 0.5}
sim: {engine: linear, duration: 1, dt: 0.001}
metrics: {windows: [1]}
