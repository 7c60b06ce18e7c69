version: 1
name: Maze
description: |
  A serpentine maze of four long walls with side pockets. The target lies in the far corner, so the field keeps
  pulling the robots against the walls between them and it, and into the pockets on the way.

world:
  width: 30.0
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
  seed: 5

conflicts:
  enabled: true
  priority: closer-to-target

robot_defaults:
  radius: 0.25
  max_speed: 1.0
  max_turn_rate: 120
  sensor_range: 3.0

obstacles:
  - {id: wall-1, type: wall, points: [[6, 0], [6, 24]], thickness: 0.3}
  - {id: wall-2, type: wall, points: [[12, 30], [12, 6]], thickness: 0.3}
  - {id: wall-3, type: wall, points: [[18, 0], [18, 24]], thickness: 0.3}
  - {id: wall-4, type: wall, points: [[24, 30], [24, 6]], thickness: 0.3}
  # pockets: short walls that make cul-de-sacs facing the target
  - {id: pocket-1, type: wall, points: [[6, 14], [9, 14], [9, 18]], thickness: 0.3}
  - {id: pocket-2, type: wall, points: [[18, 12], [15, 12], [15, 16]], thickness: 0.3}
  - {id: pocket-3, type: wall, points: [[24, 18], [27, 18], [27, 22]], thickness: 0.3}
  - {id: block, type: rect, center: [3, 12], size: [2, 2], angle: 0}

robots:
  - {id: r1, position: [2, 3], heading: 90}
  - {id: r2, position: [4, 5], heading: 90}
  - {id: r3, position: [2, 7], heading: 90}

targets:
  - {id: t1, position: [27, 27], radius: 1.5}
