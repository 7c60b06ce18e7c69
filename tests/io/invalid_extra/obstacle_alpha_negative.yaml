# defect: a negative repulsive gain
version: 1
world: {width: 20, height: 20}
obstacles:
  - {type: point, position: [3, 3], alpha: -1}
