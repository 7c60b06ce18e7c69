# Moving obstacles: constant-velocity shuttles and looped waypoint patrols between robots and targets.
version: 1
name: Moving obstacles
description: |
  Not one of the paper's figures: a check that the field, being
  re-evaluated from the sensed obstacles at every step, also copes with obstacles that move.

  What RobPath shows: twelve robots cross a hall to two targets while four obstacles move: a bar and a
  block shuttle up and down at constant velocity (bouncing off the walls), a disc patrols a rectangular
  loop round a fixed pillar and a bar sweeps a looped path in front of the targets. Each robot senses the
  obstacles where they are at each step (3 m sensor range) and is pushed round them; all twelve arrive
  without a contact.

world:
  width: 50.0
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
  max_steps: 6000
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
  - {id: shuttle-up, type: rect, center: [15, 4], size: [1.5, 6], angle: 0, motion: {velocity: [0, 0.6]}}
  - {id: shuttle-down, type: rect, center: [33, 25], size: [4, 1.5], angle: 0, motion: {velocity: [0, -0.5]}}
  - id: patrol
    type: circle
    center: [22, 9]
    radius: 1.0
    motion: {path: [[22, 9], [28, 9], [28, 21], [22, 21]], speed: 0.4, loop: true}
  - id: sweeper
    type: rect
    center: [40, 27]
    size: [1, 4]
    angle: 0
    motion: {path: [[40, 27], [40, 15], [38, 3]], speed: 0.3, loop: true}
  - {id: pillar, type: circle, center: [25, 15], radius: 1.5}

robots:
  - {group: grid, count: 12, area: [2, 6, 7, 24], heading: 0, id_prefix: r}

targets:
  - {id: t-north, position: [46, 21], radius: 1.5}
  - {id: t-south, position: [46, 9], radius: 1.5}
