# defect: a robot without an id
version: 1
world: {width: 20, height: 20}
robots:
  - {position: [1, 1]}
