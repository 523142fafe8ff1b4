# Step 2 of the IOC experiment: the paper's UR5 experiment (3 controllers x alpha 0.2/0.5/0.9)
# with the synthetic human fitted by IOC (data/ur5/experiment_ioc_fit.yaml, made by `phrisim ioc` from
# experiment_ioc_record.yaml) plus 1 N white effort noise. Plots: scripts/plot_experiment.py.
extends: experiment.yaml
name: ur5_experiment_ioc
description: "UR5, 3 controllers x 3 alpha, IOC-fitted human with 1 N white effort noise"
human:
  model: ioc
  fit: ../../data/ur5/experiment_ioc_fit.yaml
  noise: {std: 1.0, kind: white, seed: 11}
