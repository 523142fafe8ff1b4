# Step 1 of the IOC experiment (issue 4, docs/experiment.md): a recording of the ideal human
# with white effort noise (1 N, about 5 % of its 20 N peak) playing CGT at alpha 0.5 on the
# MuJoCo UR5. `phrisim ioc` turns its trajectory.csv into data/ur5/experiment_ioc_fit.yaml.
name: ur5_experiment_ioc_record
description: "UR5, CGT alpha 0.5, ideal human + 1 N white noise: the IOC recording"
plant:
  dof: 1
  M: 10          # kg, admittance mass
  D: 25          # N s/m, admittance damping
  K: 0           # N/m
task:
  z0: [0, 0]
  ref_h: [0.6, 0]
  ref_r: [0.3, 0]
weights:
  Qhh: [1, 1e-4]
  Qhr: [0, 0]
  Qrh: [0, 0]
  Qrr: [1, 1e-4]
  Rh: 5e-4
  Rr: 5e-4
controller:
  type: cgt
  alpha: 0.5
human:
  model: ideal
  noise: {std: 1.0, kind: white, seed: 7}
sim:
  engine: mujoco
  axis: x
  duration: 10
  dt: 0.001
metrics:
  windows: [3.5, 10]
