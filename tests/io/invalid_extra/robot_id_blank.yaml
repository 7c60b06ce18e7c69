# defect: an empty id
version: 1
world: {width: 20, height: 20}
robots:
  - {id: '', position: [1, 1]}
