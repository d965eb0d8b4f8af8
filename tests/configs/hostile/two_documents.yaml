# expect: :3: a second YAML document (after ---)
name: first
---
name: second
