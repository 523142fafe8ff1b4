# expect: 1:1 empty YAML document
---
