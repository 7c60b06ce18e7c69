# defect: a path of one waypoint
version: 1
world: {width: 20, height: 20}
obstacles:
  - type: circle
    center: [5, 5]
    radius: 1
    motion: {path: [[5, 5]], speed: 1}
