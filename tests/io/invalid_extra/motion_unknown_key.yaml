# defect: a misspelt motion key
version: 1
world: {width: 20, height: 20}
obstacles:
  - type: rect
    center: [5, 5]
    size: [1, 1]
    motion:
      velocty: [1, 0]
