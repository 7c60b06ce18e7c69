# defect: a polygon vertex that is not a pair
version: 1
world: {width: 20, height: 20}
obstacles:
  - type: polygon
    points:
      - [1, 1]
      - [4, 1]
      - 4
