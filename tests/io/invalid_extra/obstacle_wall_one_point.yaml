# defect: a wall with one point
version: 1
world: {width: 20, height: 20}
obstacles:
  - {type: wall, points: [[1, 1]], thickness: 0.2}
