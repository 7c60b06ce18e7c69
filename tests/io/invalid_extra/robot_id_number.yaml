# defect: an id that is a number
version: 1
world: {width: 20, height: 20}
robots:
  - {id: 7, position: [1, 1]}
