# defect: no type
version: 1
world: {width: 20, height: 20}
obstacles:
  - {center: [5, 5], radius: 1}
