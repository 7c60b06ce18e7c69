# defect: a fractional step budget
version: 1
world: {width: 20, height: 20}
sim:
  max_steps: 100.5
