extends: child.yaml
name: grandchild
controller:
  type: ncgt
sweep: {}
