extends: base.yaml
name: child
plant:
  D: 30
human:
  noise: {std: 1.5}
