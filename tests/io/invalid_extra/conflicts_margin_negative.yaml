# defect: a negative margin
version: 1
world: {width: 20, height: 20}
conflicts:
  margin: -0.1
