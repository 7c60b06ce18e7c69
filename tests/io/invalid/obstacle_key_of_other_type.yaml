# defect: size on a circle
version: 1
world: {width: 20, height: 20}
obstacles:
  - type: circle
    center: [5, 5]
    radius: 1
    size: [2, 2]
