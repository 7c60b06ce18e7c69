# defect: an alias inside its own anchor
version: 1
world: &w
  width: 20
  height: 20
  again: *w
