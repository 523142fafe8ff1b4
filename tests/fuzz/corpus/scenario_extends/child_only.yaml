extends: base.yaml
name: fuzz_child
controller: {alpha: 0.9}
metrics: {windows: [0.25]}
