# defect: two targets with one id
version: 1
world: {width: 20, height: 20}
targets:
  - {id: home, position: [5, 5]}
  - {id: home, position: [15, 15]}
