# defect: a NaN gain
version: 1
world: {width: 20, height: 20}
field:
  alpha: .nan
