# CGT whose alpha follows the force law (gain 0.1 1/(N s): the default 0.02 barely moves alpha
# here, see docs/beyond-the-paper.md): the human's push towards its own target (away from
# the robot's) raises alpha, at most 0.5 per second, within [0.05, 0.95].
extends: mind_change_base.yaml
name: mind_change_arbitrated
controller:
  type: cgt
  arbitration: {law: force, gain: 0.1, alpha_min: 0.05, alpha_max: 0.95, rate_limit: 0.5}
