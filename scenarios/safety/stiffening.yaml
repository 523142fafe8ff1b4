# A human whose arm stiffens from 1x to 60x K_h over 10 s, with a 50 ms reaction delay, under
# LQR (boundary s ~ 30 at this delay, math.md's worked example): the loop diverges near 12 s.
name: safety_stiffening
extends: ../paper/base.yaml
controller: {type: lqr}
human: {delay: 0.05, gain_scale: [[0, 1], [10, 60]]}
sim: {duration: 20, output_dt: 0.01}
metrics: {windows: [20], energy: true}
