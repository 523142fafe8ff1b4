# stiffening.yaml with an energy tank around the robot's effort (docs/safety.md): the tank
# limits what the robot injects, but the energy of this instability comes from the delayed,
# stiffening human (E_r < 0: the robot absorbs), so it diverges as well, slightly later.
name: safety_stiffening_tank
extends: stiffening.yaml
controller: {energy_tank: {enabled: true, initial: 0.5, max: 1, min: 0.01}}
