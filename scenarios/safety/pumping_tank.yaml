# pumping.yaml with the energy tank (docs/safety.md): the robot's gain switching can inject
# only what the tank holds, and the run stays bounded for the whole 40 s.
name: safety_pumping_tank
extends: pumping.yaml
controller: {energy_tank: {enabled: true, initial: 0.5, max: 1, min: 0.01}}
