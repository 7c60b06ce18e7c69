# The paper's Fig. 3: the potential around a target with three obstacles nearby.
version: 1
name: "Fig. 3: three obstacles around a target"
description: |
  A target t1 at (5, 5) in a 10 m x 10 m world without walls, with three point obstacles close to it
  (0.8 to 0.9 m away), at (0.8, 0.3), (-0.6, 0.7) and (-0.2, -0.9) relative to the target. The paper's
  figure gives no coordinates, so these positions are chosen to show what its Fig. 3 shows. Parameters:
  delta = alpha = 1, rho0 = 2 m, n = 2; one mass-point robot that knows every obstacle starts at (2, 8).

  With the classic repulsion the obstacles push the minimum off the target (to (-0.067, -0.029) relative
  to it; this is the "goal non-reachable with obstacles nearby" problem). They also add two spurious minima,
  at (0.578, -0.525) and (0.232, 0.937). With the modified repulsion (this file's technique) the target is
  the only minimum in the view, and the robot arrives.

  Plot it with: robpath field fig3_three_obstacles.yaml --out fig3.png --kind contour (or surface, line).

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
  - {id: o1, type: point, position: [5.8, 5.3]}
  - {id: o2, type: point, position: [4.4, 5.7]}
  - {id: o3, type: point, position: [4.8, 4.1]}

robots:
  - {id: r1, position: [2.0, 8.0], heading: -45, target: t1}

targets:
  - {id: t1, position: [5.0, 5.0], radius: 0.05}
