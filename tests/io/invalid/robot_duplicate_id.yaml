# defect: two robots with one id
version: 1
world: {width: 20, height: 20}
robots:
  - {id: r1, position: [2, 2]}
  - {id: r1, position: [8, 8]}
