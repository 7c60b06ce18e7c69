# defect: an angle with a unit
version: 1
world: {width: 20, height: 20}
obstacles:
  - {type: rect, center: [3, 3], size: [1, 1], angle: 90deg}
