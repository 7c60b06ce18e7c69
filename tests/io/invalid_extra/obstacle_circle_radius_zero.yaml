# defect: a zero radius
version: 1
world: {width: 20, height: 20}
obstacles:
  - {type: circle, center: [5, 5], radius: 0}
