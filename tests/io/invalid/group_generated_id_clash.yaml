# defect: an explicit robot named like a generated one
version: 1
world: {width: 20, height: 20}
robots:
  - {group: grid, count: 4, area: [1, 1, 5, 5]}
  - {id: g1-3, position: [15, 15]}
