# The UR5 with the IOC-fitted human of experiment_ioc.yaml (its fitted weights, 1 N white
# effort noise) and a robot that estimates its law online (rls). With the 0.1 s delay and the
# lag of experiment_ioc_imperfect.yaml the estimate fails (docs/estimation.md).
extends: ../ur5/experiment_ioc.yaml
name: ur5_ioc_noisy_estimated
description: "UR5, noisy IOC-fitted human, its law estimated online (rls)"
controller:
  type: cgt
  alpha: 0.5
  human_model:
    source: estimated
    estimator: {kind: rls}
    update_period: 0.01
sweep: {}
