extends: bad_base.yaml
name: child_of_bad
