# defect: a robot disc crossing the border
version: 1
world: {width: 20, height: 20}
robots:
  - {id: r1, position: [0.1, 5]}
