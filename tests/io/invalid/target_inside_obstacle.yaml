# defect: a target inside a circle
version: 1
world: {width: 20, height: 20}
obstacles:
  - {type: circle, center: [10, 10], radius: 2}
targets:
  - {position: [10.5, 10]}
