# defect: a misspelt key
version: 1
world: {width: 20, height: 20}
robot_defaults:
  max_sped: 1.0
