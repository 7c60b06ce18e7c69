# defect: a boolean where a number goes
version: 1
world: {width: 20, height: 20}
field:
  m: true
