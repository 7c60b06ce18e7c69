# defect: an L whose bars fill it
version: 1
world: {width: 20, height: 20}
obstacles:
  - {type: l, center: [10, 10], size: [3, 6], thickness: 1.5}
