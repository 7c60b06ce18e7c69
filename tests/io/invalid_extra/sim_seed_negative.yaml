# defect: a negative seed
version: 1
world: {width: 20, height: 20}
sim:
  seed: -1
