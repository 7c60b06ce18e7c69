# defect: a circle without radius
version: 1
world: {width: 20, height: 20}
obstacles:
  - {type: point, position: [1, 1]}
  - {type: circle, center: [5, 5]}
