# expect: 2:1 expected a map of keys at the top level
- a
- b
