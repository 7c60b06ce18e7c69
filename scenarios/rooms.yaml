version: 1
name: Rooms and corridors
description: |
  Two rows of rooms on either side of a corridor, joined to it by doorways 3 m wide. Each robot's target lies in
  another room, so the straight line to it crosses walls and the field alone leads into room corners and onto
  the walls beside the doorways.

world:
  width: 40.0
  height: 30.0
  walls: true

technique: modified-escape

field:
  delta: 1.0
  m: 2
  alpha: 1.0
  rho0: 2.0
  n: 2
  length_scale: 1.0
  robot_alpha: 1.0
  robot_rho0: 0.6

sim:
  dt: 0.05
  max_steps: 20000
  seed: 3

conflicts:
  enabled: true
  priority: closer-to-target

robot_defaults:
  radius: 0.25
  max_speed: 1.0
  max_turn_rate: 120
  sensor_range: 3.0

obstacles:
  # the corridor's lower side, doorways at x 7..10 and 29..32
  - {id: corridor-low-1, type: wall, points: [[0, 12], [7, 12]], thickness: 0.3}
  - {id: corridor-low-2, type: wall, points: [[10, 12], [29, 12]], thickness: 0.3}
  - {id: corridor-low-3, type: wall, points: [[32, 12], [40, 12]], thickness: 0.3}
  # the corridor's upper side, doorways at x 3..6, 18.5..21.5 and 34..37
  - {id: corridor-high-1, type: wall, points: [[0, 18], [3, 18]], thickness: 0.3}
  - {id: corridor-high-2, type: wall, points: [[6, 18], [18.5, 18]], thickness: 0.3}
  - {id: corridor-high-3, type: wall, points: [[21.5, 18], [34, 18]], thickness: 0.3}
  - {id: corridor-high-4, type: wall, points: [[37, 18], [40, 18]], thickness: 0.3}
  # room dividers
  - {id: divider-low, type: wall, points: [[20, 0], [20, 12]], thickness: 0.3}
  - {id: divider-high-1, type: wall, points: [[13, 18], [13, 30]], thickness: 0.3}
  - {id: divider-high-2, type: wall, points: [[27, 18], [27, 30]], thickness: 0.3}
  # furniture
  - {id: table, type: rect, center: [30, 5], size: [4, 2], angle: 0}
  - {id: cupboard, type: rect, center: [20, 26], size: [2.5, 1.2], angle: 0}

robots:
  - {id: r1, position: [4, 4], heading: 0, target: t-east}
  - {id: r2, position: [15, 6], heading: 90, target: t-east}
  - {id: r3, position: [36, 3], heading: 180, target: t-north-west}
  - {id: r4, position: [25, 9], heading: 90, target: t-north-west}
  - {id: r5, position: [6, 26], heading: 0, target: t-south}
  - {id: r6, position: [33, 26], heading: 180, target: t-south-west}

targets:
  - {id: t-east, position: [33, 24], radius: 1.0}
  - {id: t-north-west, position: [6, 23], radius: 1.0}
  - {id: t-south, position: [28, 8], radius: 1.0}
  - {id: t-south-west, position: [10, 4], radius: 1.0}
