# defect: enabled as a number
version: 1
world: {width: 20, height: 20}
conflicts:
  enabled: 1
