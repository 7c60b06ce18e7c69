# defect: an explicit id equal to a later default
version: 1
world: {width: 20, height: 20}
obstacles:
  - {id: o2, type: point, position: [3, 3]}
  - {type: point, position: [8, 8]}
