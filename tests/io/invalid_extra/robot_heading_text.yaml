# defect: a heading that is a word
version: 1
world: {width: 20, height: 20}
robots:
  - id: r1
    position: [1, 1]
    heading: east
