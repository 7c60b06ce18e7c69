# defect: an application tag
version: 1
world: {width: 20, height: 20}
targets:
  - {id: t1, position: !vec [1, 1]}
