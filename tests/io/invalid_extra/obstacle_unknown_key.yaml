# defect: centre instead of center
version: 1
world: {width: 20, height: 20}
obstacles:
  - {type: circle, centre: [1, 1], radius: 1}
