# defect: a U whose bars meet
version: 1
world: {width: 20, height: 20}
obstacles:
  - type: u
    center: [10, 10]
    size: [4, 6]
    thickness: 2
