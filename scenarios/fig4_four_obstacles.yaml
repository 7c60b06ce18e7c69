# The paper's Fig. 4: the potential around a target with four obstacles nearby.
version: 1
name: "Fig. 4: four obstacles around a target"
description: |
  A target t1 at (5, 5) in a 10 m x 10 m world without walls, ringed by four point obstacles 0.8 to 1.0 m
  away, at (0.7, 0.4), (-0.5, 0.8), (-0.8, -0.5) and (0.4, -0.9) relative to the target. The paper's figure
  gives no coordinates, so these positions are chosen to show what its Fig. 4 shows. Parameters:
  delta = alpha = 1, rho0 = 2 m, n = 2; one mass-point robot that knows every obstacle starts at (8.5, 1.5).

  With the classic repulsion the minimum near the target is off the target (at (-0.044, -0.042) relative
  to it), and there is one more minimum outside each gap between neighbouring obstacles, four in all.
  With the modified repulsion (this file's technique) the target is the only minimum in the view, and the
  robot slips between two obstacles to reach it.

  Plot it with: robpath field fig4_four_obstacles.yaml --out fig4.png --kind surface (or contour, line).

world:
  width: 10.0
  height: 10.0
  walls: false

technique: modified

field:
  delta: 1.0
  m: 2
  alpha: 1.0
  rho0: 2.0
  n: 2
  length_scale: 1.0

sim:
  dt: 0.05
  max_steps: 2000
  seed: 0

conflicts:
  enabled: false

robot_defaults:
  radius: 0.0
  max_speed: 1.0
  max_turn_rate: 120
  sensor_range: 20.0

obstacles:
  - {id: o1, type: point, position: [5.7, 5.4]}
  - {id: o2, type: point, position: [4.5, 5.8]}
  - {id: o3, type: point, position: [4.2, 4.5]}
  - {id: o4, type: point, position: [5.4, 4.1]}

robots:
  - {id: r1, position: [8.5, 1.5], heading: 135, target: t1}

targets:
  - {id: t1, position: [5.0, 5.0], radius: 0.05}
