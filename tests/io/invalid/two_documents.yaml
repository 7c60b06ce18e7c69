# defect: a second YAML document
version: 1
world: {width: 20, height: 20}
---
version: 1
