# expect: 3:1 second YAML document
name: a
---
name: b
