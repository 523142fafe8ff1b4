# expect: 2:10 cannot read base file
extends: not_here.yaml
name: x
