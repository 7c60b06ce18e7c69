# defect: a robot inside a rectangle
version: 1
world: {width: 20, height: 20}
obstacles:
  - {type: rect, center: [10, 10], size: [4, 4]}
robots:
  - {id: r1, position: [2, 2]}
  - {id: r2, position: [11, 10]}
