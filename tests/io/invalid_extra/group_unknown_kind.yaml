# defect: a group kind the format does not have
version: 1
world: {width: 20, height: 20}
robots:
  - {group: hexagonal, count: 4, area: [1, 1, 5, 5]}
