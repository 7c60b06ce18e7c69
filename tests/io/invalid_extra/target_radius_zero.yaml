# defect: a target nobody can reach
version: 1
world: {width: 20, height: 20}
targets:
  - id: t1
    position: [5, 5]
    radius: 0
