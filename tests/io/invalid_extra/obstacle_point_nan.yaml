# defect: a NaN coordinate
version: 1
world: {width: 20, height: 20}
obstacles:
  - type: point
    position: [5, .nan]
