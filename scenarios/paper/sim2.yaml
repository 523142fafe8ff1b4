# Simulation 2 (Fig. 2): the robot cares ten times less about its position,
# Qrr = diag(0.1, 1e-4), with alpha from 0.01 to 0.9.
extends: base.yaml
name: sim2
weights:
  Qrr: [0.1, 1e-4]
metrics:
  windows: [3.5, 10]
sweep:
  controller.alpha: [0.01, 0.05, 0.1, 0.2, 0.5, 0.9]
  controller.type: [cgt, lqr, ncgt]
