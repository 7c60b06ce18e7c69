# defect: a wall whose points coincide
version: 1
world: {width: 20, height: 20}
obstacles:
  - {type: wall, points: [[3, 3], [3, 3]]}
