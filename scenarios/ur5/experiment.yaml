# The paper's UR5 experiment (Franceschi et al., Section III-B) on phrisim's MuJoCo UR5: the end
# effector is moved along the base x axis in admittance mode by the measured human force and the
# robot's virtual effort; the three controllers at alpha in {0.2, 0.5, 0.9}, the human aiming at
# 0.6 m and the robot at 0.3 m, costs over the first 3.5 s. See docs/ur5-model.md.
name: ur5_experiment
description: "UR5 in MuJoCo, 1-DOF admittance along x, ideal human on the handle"
plant:
  dof: 1
  M: 10          # kg, admittance mass
  D: 25          # N s/m, admittance damping
  K: 0           # N/m
task:
  z0: [0, 0]         # [dx (m), v (m/s)] from the start pose (keyframe "home")
  ref_h: [0.6, 0]    # the human's target
  ref_r: [0.3, 0]    # the robot's target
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
sim:
  engine: mujoco
  axis: x            # base frame
  duration: 10       # s
  dt: 0.001          # s, MuJoCo's timestep
  sensor: {noise_std: 0, bias: 0, filter_tau: 0, deadband: 0, seed: 2}
metrics:
  windows: [3.5, 10]
sweep:
  controller.type: [cgt, lqr, ncgt]
  controller.alpha: [0.2, 0.5, 0.9]
