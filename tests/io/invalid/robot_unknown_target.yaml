# defect: a target id that does not exist
version: 1
world: {width: 20, height: 20}
robots:
  - {id: r1, position: [2, 2], target: goal}
targets:
  - {id: gaol, position: [15, 15]}
