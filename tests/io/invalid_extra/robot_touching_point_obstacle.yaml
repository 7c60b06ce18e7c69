# defect: a robot disc over a point obstacle
version: 1
world: {width: 20, height: 20}
obstacles:
  - {type: point, position: [5, 5]}
robots:
  - {id: r1, position: [5.2, 5]}
