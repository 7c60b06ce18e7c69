# defect: an area with x0 > x1
version: 1
world: {width: 20, height: 20}
robots:
  - {group: grid, count: 4, area: [5, 1, 1, 5]}
