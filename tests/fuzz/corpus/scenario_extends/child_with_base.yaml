extends: base.yaml
name: child
plant: {D: 30}
sweep: {controller.alpha: [0.3, 0.6]}
#--- base
name: base
plant: {dof: 1, M: 10, D: 25, K: 0}
controller: {type: lqr, alpha: 0.3}
human: {noise: {std: 0.5, seed: 7}}
