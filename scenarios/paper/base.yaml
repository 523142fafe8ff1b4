# The paper's simulation parameters (Franceschi et al., Section III-A; math.md "Paper
# parameters"). The sim*.yaml and fig4.yaml files extend this base and change what each
# experiment varies.
name: paper_base
description: "1-DOF impedance plant and the IOC-fitted weights of the paper's simulations"
plant:
  dof: 1
  M: 10          # kg
  D: 25          # N s/m
  K: 0           # N/m
task:
  z0: [0, 0]         # [dx (m), v (m/s)]
  ref_h: [1, 0]      # the human's target
  ref_r: [0.5, 0]    # the robot's target
weights:
  Qhh: [1, 1e-4]     # diag(position, velocity)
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
sim:
  engine: linear
  duration: 10       # s
  dt: 0.001          # s
metrics:
  windows: [10]
