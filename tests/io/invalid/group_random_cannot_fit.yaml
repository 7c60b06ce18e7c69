# defect: a random group too large for its area
version: 1
world: {width: 20, height: 20}
robots:
  - {id: r1, position: [15, 15]}
  - {group: random, count: 500, area: [0, 0, 4, 4]}
