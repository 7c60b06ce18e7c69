# defect: a negative radius
version: 1
world: {width: 20, height: 20}
robot_defaults:
  radius: -0.25
