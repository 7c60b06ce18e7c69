# defect: an explicit robot on a robot of an earlier group
version: 1
world: {width: 20, height: 20}
robots:
  - {group: grid, count: 4, area: [0, 0, 4, 4]}
  - {id: late, position: [1, 1]}
