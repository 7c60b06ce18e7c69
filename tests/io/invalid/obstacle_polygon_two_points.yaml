# defect: a polygon with two points
version: 1
world: {width: 20, height: 20}
obstacles:
  - {type: polygon, points: [[0, 0], [2, 0]]}
