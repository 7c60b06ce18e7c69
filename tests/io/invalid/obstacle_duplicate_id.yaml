# defect: two obstacles with one id
version: 1
world: {width: 20, height: 20}
obstacles:
  - {id: box, type: rect, center: [3, 3], size: [1, 1]}
  - {id: box, type: rect, center: [8, 8], size: [1, 1]}
