# defect: a robot that cannot move
version: 1
world: {width: 20, height: 20}
robots:
  - {id: r1, position: [1, 1], max_speed: 0}
