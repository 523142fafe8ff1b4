# The UR5 experiment (CGT, alpha 0.5) in MuJoCo with a robot that does not know the human: it
# believes the human aims at its own target (prior ref_h = ref_r = 0.3 m) and estimates the
# human's law from the wrist sensor's force (rls), re-solving every 10 ms.
extends: ../ur5/experiment.yaml
name: ur5_estimated
description: "UR5 in MuJoCo, the human's target and gain estimated online (rls)"
controller:
  type: cgt
  alpha: 0.5
  human_model:
    source: estimated
    estimator: {kind: rls}
    update_period: 0.01
sweep: {}
