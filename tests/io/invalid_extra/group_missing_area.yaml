# defect: a group without an area
version: 1
world: {width: 20, height: 20}
robots:
  - {group: random, count: 4}
