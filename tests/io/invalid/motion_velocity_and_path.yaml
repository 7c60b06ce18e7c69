# defect: both motion kinds
version: 1
world: {width: 20, height: 20}
obstacles:
  - type: circle
    center: [5, 5]
    radius: 1
    motion:
      velocity: [1, 0]
      path: [[5, 5], [9, 5]]
