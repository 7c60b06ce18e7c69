# defect: a negative width
version: 1
world: {width: 20, height: 20}
obstacles:
  - type: rect
    center: [5, 5]
    size: [-2, 1]
