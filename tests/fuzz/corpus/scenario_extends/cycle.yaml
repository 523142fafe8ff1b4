extends: base.yaml
name: child
#--- base
extends: child.yaml
name: base
