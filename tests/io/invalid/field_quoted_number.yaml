# defect: a number in quotes
version: 1
world: {width: 20, height: 20}
field:
  delta: '1.0'
