# defect: a misspelt field key
version: 1
world: {width: 20, height: 20}
field:
  delta: 1.0
  rh0: 2.0
