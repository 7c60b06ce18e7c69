# Two teams swap sides through one narrow corridor: the conflict resolver decides who goes first.
version: 1
name: Corridor swap
description: |
  Eight robots on each side of a wall must pass through a 3 m wide corridor to reach the
  opposite side. Without the Petri-net conflict resolver they meet head-on in the middle.

world:
  width: 50.0
  height: 20.0
  walls: true

technique: modified-escape

sim:
  dt: 0.05
  max_steps: 30000
  seed: 1

conflicts:
  enabled: true
  priority: closer-to-target
  horizon: 2.0
  margin: null

robot_defaults:
  radius: 0.3
  max_speed: 0.8
  max_turn_rate: 90
  sensor_range: 4.0

obstacles:
  - {id: upper-block, type: rect, center: [25, 15.75], size: [10, 8.5]}
  - {id: lower-block, type: rect, center: [25, 4.25], size: [10, 8.5]}

robots:
  - {group: grid, count: 8, area: [2, 4, 8, 16], heading: 0, id_prefix: west-, target: east-goal}
  - {group: grid, count: 8, area: [42, 4, 48, 16], heading: 180, id_prefix: east-, target: west-goal}

targets:
  - {id: east-goal, position: [45, 10], radius: 3.0}
  - {id: west-goal, position: [5, 10], radius: 3.0}
