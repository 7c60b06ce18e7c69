# A swarm: two hundred robots scattered at random stream to three targets around a field of pillars.
version: 1
name: Swarm of 200
description: |
  Two hundred robots placed at random (from sim.seed) on the left half; each heads for the
  nearest of three targets on the right, weaving between pillars and past an L-shaped wall.
  Arrived robots park on the rim of their target, so each target has a 9 m radius: room for its share.

world:
  width: 120.0
  height: 80.0
  walls: true

technique: modified-escape

field:
  rho0: 1.5
  robot_rho0: 0.6

sim:
  dt: 0.05
  max_steps: 40000
  seed: 7

robot_defaults:
  radius: 0.2
  max_speed: 1.2
  max_turn_rate: 180
  sensor_range: 3.0

obstacles:
  - {type: circle, center: [70, 20], radius: 2}
  - {type: circle, center: [70, 40], radius: 2}
  - {type: circle, center: [70, 60], radius: 2}
  - {type: circle, center: [82, 30], radius: 2}
  - {type: circle, center: [82, 50], radius: 2}
  - {type: l, center: [92, 40], size: [6, 10], thickness: 1, angle: 0}
  - {type: rect, center: [60, 75], size: [4, 4], angle: 45, motion: {velocity: [0.3, 0]}}

robots:
  - {group: random, count: 200, area: [2, 2, 50, 78], id_prefix: s}

targets:
  - {id: t-high, position: [110, 62], radius: 9.0}
  - {id: t-mid, position: [110, 40], radius: 9.0}
  - {id: t-low, position: [110, 15], radius: 9.0}
