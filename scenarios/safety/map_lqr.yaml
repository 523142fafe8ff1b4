# The stability map of the lqr controller (docs/safety.md): the paper's 1-DOF task with a
# stiffening human (human.gain_scale) and a reaction delay, 20 s each. Points past the
# boundary of `phrisim stability` end with status diverged (exit 1) when |z| passes 1e6.
name: safety_map_lqr
extends: ../paper/base.yaml
controller: {type: lqr}
sim: {duration: 20, output_dt: 0.01}
metrics: {windows: [20], energy: true}
sweep:
  human.delay: [0, 0.02, 0.05]
  human.gain_scale: [1, 5, 10, 20, 30, 45, 60]
