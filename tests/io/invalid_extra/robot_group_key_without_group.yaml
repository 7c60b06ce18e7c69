# defect: count on an explicit robot
version: 1
world: {width: 20, height: 20}
robots:
  - id: r1
    position: [1, 1]
    count: 5
