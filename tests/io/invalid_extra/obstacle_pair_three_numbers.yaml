# defect: a centre with three numbers
version: 1
world: {width: 20, height: 20}
obstacles:
  - {type: circle, center: [5, 5, 1], radius: 1}
