# defect: a wall without thickness
version: 1
world: {width: 20, height: 20}
obstacles:
  - type: wall
    points: [[1, 1], [5, 1]]
    thickness: 0
