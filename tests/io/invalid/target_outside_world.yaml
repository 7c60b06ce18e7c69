# defect: a target beyond the top
version: 1
world: {width: 20, height: 20}
targets:
  - {id: t1, position: [5, 5]}
  - {id: t2, position: [5, 21]}
