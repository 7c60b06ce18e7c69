# defect: obstacles as a mapping
version: 1
world: {width: 20, height: 20}
obstacles:
  type: rect
  center: [1, 1]
