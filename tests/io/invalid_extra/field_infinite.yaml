# defect: an infinite distance
version: 1
world: {width: 20, height: 20}
field:
  rho0: .inf
