# Simulation 3 (Fig. 3): alpha = 0.5 and the robot's effort weight Rr varied.
extends: base.yaml
name: sim3
controller:
  alpha: 0.5
metrics:
  windows: [3.5, 10]
sweep:
  weights.Rr: [5e-5, 1e-4, 1e-3]
  controller.type: [cgt, lqr, ncgt]
