version: 1
name: Conflict - swap through a corridor 3r wide
description: |
  Two long walls (rectangles reaching the world border) leave a corridor 0.75 m wide, three robot
  radii, from x = 8 to x = 18: the only way from one half of the world to the other. One robot starts
  at each end and its target is beyond the other end. Two robots cannot pass each other inside, so
  they meet in the middle, the net pairs them, and the winner is blocked by the standing loser.
  Nobody may wait forever: the T4' swap, the T_neg timeout or the escape layer must end the stand-off
  (here the escape layer of modified-escape backs one robot out along the walls, the other passes,
  then the first goes through). field.rho0 is 0.2 m instead of the default 2 m: with 2 m the wall
  faces around the mouth make a spurious minimum in front of it and no robot ever enters.

world:
  width: 26.0
  height: 10.0
  walls: true

technique: modified-escape

field:
  rho0: 0.2
  robot_rho0: 1.0

sim:
  dt: 0.05
  max_steps: 8000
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
  - {id: upper-wall, type: rect, center: [13.0, 7.6875], size: [10.0, 4.625]}
  - {id: lower-wall, type: rect, center: [13.0, 2.3125], size: [10.0, 4.625]}

robots:
  - {id: west, position: [5.0, 5.0], heading: 0, target: t-east}
  - {id: east, position: [21.0, 5.0], heading: 180, target: t-west}

targets:
  - {id: t-east, position: [21.0, 5.0], radius: 0.3}
  - {id: t-west, position: [5.0, 5.0], radius: 0.3}
