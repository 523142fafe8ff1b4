# Variant of experiment_ioc.yaml with a human that departs further from the model: band-
# limited (OU) effort noise, a 100 ms reaction delay and a 50 ms neuromuscular lag.
extends: experiment_ioc.yaml
name: ur5_experiment_ioc_imperfect
description: "UR5, IOC-fitted human with OU noise, 0.1 s delay and 0.05 s lag"
human:
  noise: {std: 1.5, kind: ou, tau: 0.2, seed: 11}
  delay: 0.1
  lag: 0.05
