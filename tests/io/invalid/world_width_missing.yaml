# defect: world without width
version: 1
world:
  height: 20
