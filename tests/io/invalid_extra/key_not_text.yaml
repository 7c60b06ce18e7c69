# defect: a boolean key (YAML 1.1 'on')
version: 1
world: {width: 20, height: 20}
sim:
  on: 3
