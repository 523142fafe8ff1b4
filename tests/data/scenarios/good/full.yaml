# Every key written out (none left to defaults), 2 DOF, full matrices.
name: full-2dof_v1.0
description: "every key, 2 DOF"
plant:
  dof: 2
  M: [[10, 1], [1, 8]]
  D: [20, 30]
  K: 0
task:
  z0: [0, 0, 0.1, 0]
  ref_h: [1, -1, 0, 0]
  ref_r: [0.5, 0.25, 0, 0]
weights:
  Qhh: [1, 2, 1e-4, 1e-4]
  Qhr: 0
  Qrh: [[0.1, 0, 0, 0], [0, 0.1, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0]]
  Qrr: 1e-3
  Rh: [5e-4, 6e-4]
  Rr: [[5e-4, 1e-5], [1e-5, 5e-4]]
  Rhr: 1e-5
  Rrh: [0, 1e-5]
controller:
  type: switching
  alpha: [[0, 0.3], [2.5, 0.7], [5, 0.6]]
  switching: {human_leads: cgt, robot_leads: lqr, threshold: 0.4, hysteresis: 0.1, blend: 0.2}
human:
  model: ioc
  fit: ../fits/fit.yaml
  noise: {std: 0.25, kind: ou, tau: 0.05, seed: 18446744073709551615}
  delay: 0.12
  lag: 0.08
  saturation: 40
  rate_limit: .inf
  belief: {type: lqr, alpha: 0.9}
sim:
  engine: mujoco
  duration: 5
  dt: 0.002
  output_dt: 0.01
  axis: z
  sensor: {noise_std: 0.1, bias: -0.3, filter_tau: 0.01, deadband: 0.05, seed: 99}
metrics:
  windows: [0.5, 3.5, 5]
video:
  enabled: true
  width: 1280
  height: 720
  fps: 60
  camera: track
  backend: egl
  quality: high
