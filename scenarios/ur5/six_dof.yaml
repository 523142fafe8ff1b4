# The Cartesian game in 6 DOF on the UR5 in MuJoCo (issue 7, docs/beyond-the-paper.md): the
# handle's position and orientation x = [p; phi] (base frame; phi the rotation vector from the
# start pose), moved in admittance mode by the human's measured force and torque and the robot's
# virtual wrench. The human wants the handle 0.25 m along x, 0.1 m along y and turned 0.4 rad
# about z; the robot wants it 0.1 m along x and not turned. The three controllers at alpha 0.5.
name: ur5_six_dof
description: "UR5 in MuJoCo, 6-DOF admittance (position and orientation), ideal human"
plant:
  dof: 6
  M: [10, 10, 10, 0.5, 0.5, 0.5]       # kg, kg m^2
  D: [25, 25, 25, 1.25, 1.25, 1.25]    # N s/m, N m s/rad
  K: 0
task:
  z0: [0, 0, 0, 0, 0, 0,   0, 0, 0, 0, 0, 0]
  ref_h: [0.25, 0.1, 0, 0, 0, 0.4,   0, 0, 0, 0, 0, 0]
  ref_r: [0.1, 0, 0, 0, 0, 0,   0, 0, 0, 0, 0, 0]
weights:
  Qhh: [1, 1, 1, 0.5, 0.5, 0.5,   1e-4, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4]
  Qrr: [1, 1, 1, 0.5, 0.5, 0.5,   1e-4, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4]
  Qhr: 0
  Qrh: 0
  Rh: [5e-4, 5e-4, 5e-4, 5e-2, 5e-2, 5e-2]   # torques of a few N m
  Rr: [5e-4, 5e-4, 5e-4, 5e-2, 5e-2, 5e-2]
controller:
  type: cgt
  alpha: 0.5
human:
  model: ideal
sim:
  engine: mujoco
  axes: [x, y, z, rx, ry, rz]   # base frame
  duration: 5
  dt: 0.001
metrics:
  windows: [5]
sweep:
  controller.type: [cgt, lqr, ncgt]
