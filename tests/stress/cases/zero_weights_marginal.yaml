# expect: refused
# Undamped spring (eigenvalues +-i sqrt(K/M)) and all state weights zero: the oscillation is
# unobservable on the imaginary axis; no stabilising solution.
name: stress_zero_weights_marginal
plant: {dof: 1, M: 1, D: 0, K: 100}
weights: {Qhh: 0, Qrr: 0, Rh: 1, Rr: 1}
controller: {type: cgt, alpha: 0.5}
sim: {engine: linear, duration: 1, dt: 0.001}
metrics: {windows: [1]}
