# defect: two robots on top of each other
version: 1
world: {width: 20, height: 20}
robots:
  - {id: r1, position: [5, 5]}
  - {id: r2, position: [8, 8]}
  - {id: r3, position: [5.3, 5]}
