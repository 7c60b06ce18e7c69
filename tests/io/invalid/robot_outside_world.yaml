# defect: a robot beyond the right edge
version: 1
world: {width: 20, height: 20}
robots:
  - {id: r1, position: [1, 1]}
  - {id: r2, position: [25, 5]}
