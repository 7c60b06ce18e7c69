# defect: a fractional count
version: 1
world: {width: 20, height: 20}
robots:
  - group: random
    count: 2.5
    area: [1, 1, 5, 5]
