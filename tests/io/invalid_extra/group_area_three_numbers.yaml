# defect: an area of three numbers
version: 1
world: {width: 20, height: 20}
robots:
  - {group: grid, count: 4, area: [1, 1, 5]}
