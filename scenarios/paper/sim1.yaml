# Simulation 1 of the paper (Fig. 1): the three controllers at alpha in {0.2, 0.5, 0.9}.
extends: base.yaml
name: sim1
metrics:
  windows: [3.5, 10]
sweep:
  controller.alpha: [0.2, 0.5, 0.9]
  controller.type: [cgt, lqr, ncgt]
