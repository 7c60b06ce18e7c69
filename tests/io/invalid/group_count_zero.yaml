# defect: an empty group
version: 1
world: {width: 20, height: 20}
robots:
  - {group: grid, count: 0, area: [1, 1, 5, 5]}
