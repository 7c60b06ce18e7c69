# defect: a grid group whose area is covered by an obstacle
version: 1
world: {width: 20, height: 20}
obstacles:
  - {type: rect, center: [5, 5], size: [8, 8]}
robots:
  - {group: grid, count: 9, area: [2, 2, 8, 8]}
