version: 1
name: the mouth of a corridor in the maze
description: >-
  Seven agents of a 50-agent run on a maze (bench_maps.py's, seed 5: --variant 1) as they stood at 250 s: a4
  and a21 parked side by side on the goals at the top of a two-cell corridor, closing it; a10 and a28 below
  them, bound up the corridor and left; a22 and a23 parked in its left lane, a8 further down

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
    file: maze-32-32-2-seed5.map
    cell_size: 1.0
    origin: [0.0, 0.0]
    unknown: occupied

robots:
  - {id: a4, position: [23.403, 28.507], heading: -4.0, target: g4}
  - {id: a8, position: [25.765, 20.099], heading: -123.7, target: g8}
  - {id: a10, position: [23.330, 27.584], heading: -136.6, target: g10}
  - {id: a21, position: [22.480, 28.596], heading: -78.1, target: g21}
  - {id: a22, position: [22.493, 26.598], heading: -85.5, target: g22}
  - {id: a23, position: [22.590, 24.536], heading: -158.4, target: g23}
  - {id: a28, position: [23.479, 25.337], heading: -86.4, target: g28}
targets:
  - {id: g4, position: [23.5, 28.5], radius: 0.1}
  - {id: g8, position: [16.5, 30.5], radius: 0.1}
  - {id: g10, position: [20.5, 18.5], radius: 0.1}
  - {id: g21, position: [22.5, 28.5], radius: 0.1}
  - {id: g22, position: [22.5, 26.5], radius: 0.1}
  - {id: g23, position: [22.5, 24.5], radius: 0.1}
  - {id: g28, position: [10.5, 29.5], radius: 0.1}
