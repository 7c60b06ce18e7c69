# defect: a robot without a position
version: 1
world: {width: 20, height: 20}
robots:
  - {id: r1, position: [1, 1]}
  - {id: r2, heading: 90}
