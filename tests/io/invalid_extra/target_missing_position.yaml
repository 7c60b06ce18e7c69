# defect: a target without a position
version: 1
world: {width: 20, height: 20}
targets:
  - {id: t1, radius: 2}
