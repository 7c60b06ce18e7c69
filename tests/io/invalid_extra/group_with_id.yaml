# defect: an id on a group
version: 1
world: {width: 20, height: 20}
robots:
  - {group: grid, count: 4, area: [1, 1, 5, 5], id: team}
