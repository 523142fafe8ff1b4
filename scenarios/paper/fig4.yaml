# Fig. 4: the players' costs over the whole 10 s versus alpha, for the three controllers
# (19 x 3 = 57 points).
extends: base.yaml
name: fig4
metrics:
  windows: [10]
sweep:
  controller.alpha: [0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5,
                     0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9, 0.95]
  controller.type: [cgt, lqr, ncgt]
