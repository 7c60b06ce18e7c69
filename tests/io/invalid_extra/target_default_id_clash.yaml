# defect: a default target id equal to an explicit one
version: 1
world: {width: 20, height: 20}
targets:
  - {position: [5, 5]}
  - {id: t1, position: [15, 15]}
