version: 1
name: a pocket of the maze
description: >-
  Five agents of a 50-agent run on a maze (bench_maps.py's, seed 4) as they stood at 105 s: a5 in the
  corner of a dead-end pocket, between robots parked on and heading for the pocket's three goals; its own goal
  lies behind the pocket's floor, about 60 m round

world:
  width: 32.0
  height: 32.0
  walls: true

technique: wavefront

field:
  delta: 1.0
  m: 2.0
  alpha: 1.0
  rho0: 0.5
  n: 2.0
  length_scale: 45.255
  robot_alpha: 1.0
  robot_rho0: 1.0
  robot_vortex: 4.0

sim:
  dt: 0.05
  max_steps: 20000
  seed: 0

conflicts:
  enabled: true
  priority: closer-to-target
  horizon: 2.0
  margin: null
  give_way: true

robot_defaults:
  radius: 0.3
  max_speed: 1.0
  max_turn_rate: 120.0
  sensor_range: 3.0

obstacles:
  - type: map
    id: map
    file: maze-32-32-2.map
    cell_size: 1.0
    origin: [0.0, 0.0]
    unknown: occupied

robots:
  - {id: a5, position: [7.357, 20.367], heading: -52.7, target: g5}
  - {id: a15, position: [8.29, 20.474], heading: -161.3, target: g15}
  - {id: a20, position: [8.498, 21.353], heading: -28.6, target: g20}
  - {id: a31, position: [7.654, 20.957], heading: -37.6, target: g31}
  - {id: a33, position: [10.003, 21.405], heading: -28.0, target: g33}
targets:
  - {id: g5, position: [7.5, 18.5], radius: 0.1}
  - {id: g15, position: [8.5, 20.5], radius: 0.1}
  - {id: g20, position: [21.5, 26.5], radius: 0.1}
  - {id: g31, position: [7.5, 20.5], radius: 0.1}
  - {id: g33, position: [9.5, 21.5], radius: 0.1}
