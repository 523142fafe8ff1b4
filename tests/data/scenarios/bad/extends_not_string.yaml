# expect: 2:10 extends: expected the path
extends: [a.yaml]
