# defect: a key written twice
version: 1
world:
  width: 20
  height: 20
  width: 30
