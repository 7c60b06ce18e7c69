# defect: negative height
version: 1
world:
  width: 20
  height: -5
