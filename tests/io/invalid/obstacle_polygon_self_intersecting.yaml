# defect: a bow-tie polygon
version: 1
world: {width: 20, height: 20}
obstacles:
  - type: polygon
    points: [[1, 1], [4, 4], [4, 1], [1, 4]]
