extends: sub/none.yaml
name: child
