# The mind-change task under role switching (beyond/mind_change_switching.yaml) with an energy
# tank: what the tank holds back of the robot's effort and what that costs in J_h and J_r.
name: safety_switching_tank
extends: ../beyond/mind_change_switching.yaml
controller: {energy_tank: {enabled: true, initial: 0.5, max: 1, min: 0.01}}
metrics: {energy: true}
