# The scenario the editor opens with: ten robots cross a small yard with obstacles of several kinds.
version: 1
name: A small yard
description: |
  Ten robots start on the left and cross to two targets on the right, past a rectangle, a circle,
  a triangle, a wall and a U-shaped dead end; one circle moves up and down the middle.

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
  robot_rho0: 1.0

sim:
  dt: 0.05
  max_steps: 20000
  seed: 0

conflicts:
  enabled: true
  priority: closer-to-target
  horizon: 2.0
  margin: null

robot_defaults:
  radius: 0.25
  max_speed: 1.0
  max_turn_rate: 120
  sensor_range: 3.0

obstacles:
  - {id: crate, type: rect, center: [12, 20], size: [3, 2], angle: 20}
  - {id: pillar, type: circle, center: [14, 9], radius: 1.5}
  - {id: post, type: point, position: [20, 15]}
  - {id: rock, type: polygon, points: [[24, 21], [28, 22], [25, 25]]}
  - {id: fence, type: wall, points: [[26, 4], [26, 10], [30, 12]], thickness: 0.3}
  - {id: trap, type: u, center: [31, 17], size: [4, 5], thickness: 0.4, angle: 90}
  - id: patrol
    type: circle
    center: [20, 6]
    radius: 0.8
    motion: {path: [[20, 6], [20, 24]], speed: 0.3, loop: true}

robots:
  - {id: r1, position: [3, 4], heading: 0}
  - {id: r2, position: [3, 7], heading: 0}
  - {id: r3, position: [3, 10], heading: 0}
  - {id: r4, position: [3, 13], heading: 0}
  - {id: r5, position: [3, 16], heading: 0}
  - {id: r6, position: [3, 19], heading: 0, target: north}
  - {id: r7, position: [3, 22], heading: 0, target: north}
  - {id: r8, position: [3, 25], heading: 0, target: north}
  - {id: r9, position: [6, 8], heading: 0, target: south, max_speed: 0.8}
  - {id: r10, position: [6, 22], heading: 0, max_speed: 0.8}

targets:
  - {id: north, position: [37, 24], radius: 1.0}
  - {id: south, position: [37, 6], radius: 1.0}
