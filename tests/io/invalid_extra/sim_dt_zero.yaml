# defect: zero time step
version: 1
world: {width: 20, height: 20}
sim:
  dt: 0
