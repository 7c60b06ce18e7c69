# defect: a shape the format does not have
version: 1
world: {width: 20, height: 20}
obstacles:
  - type: hexagon
    center: [5, 5]
