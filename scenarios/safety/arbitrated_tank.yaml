# The mind-change task under the force law (beyond/mind_change_arbitrated.yaml) with an energy
# tank (docs/safety.md).
name: safety_arbitrated_tank
extends: ../beyond/mind_change_arbitrated.yaml
controller: {energy_tank: {enabled: true, initial: 0.5, max: 1, min: 0.01}}
metrics: {energy: true}
