# The paper's Fig. 1 and Fig. 2: three point obstacles around a target trap the classic field.
version: 1
name: "Fig. 1: three point obstacles trap the classic field"
description: |
  The scene of the paper's Fig. 1, moved by (5, 5) into a 10 m x 10 m world without walls: the target t1 at
  (5, 5) and three point obstacles at (0.5, 0), (-1, 0) and (-0.5, 0.5) relative to it, with delta = alpha = 1,
  rho0 = 2 m and n = 2. One mass-point robot (radius 0) that knows every obstacle (sensor range 20 m) starts
  at (3, 3).

  What the paper shows: Fig. 2 plots the classic potential along the x axis and says the robot is trapped
  at x = -0.2. That number comes from reading the printed Eq. (9B) literally, with per-axis distances
  (it gives -0.2336).

  What RobPath shows, with Euclidean distances: along the x axis the classic potential's minimum between the
  obstacles is at x = -0.1322 relative to the target. It is not a 2-D critical point (dU/dy = 2.32 there),
  so no robot stops at it. The classic field has two true local minima, at (-0.110, -0.754) and
  (0.412, 0.915) relative to the target, and no minimum at the target itself. This robot descends to the
  lower one and stays there, 0.76 m short of the target. Switch to the modified technique (n = 2) and the
  target becomes the only minimum, so the robot arrives.

  Plot it with: robpath field fig1_classic_trap.yaml --out fig1.png --kind line (or contour, surface).

world:
  width: 10.0
  height: 10.0
  walls: false

technique: classic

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
  - {id: o1, type: point, position: [5.5, 5.0]}
  - {id: o2, type: point, position: [4.0, 5.0]}
  - {id: o3, type: point, position: [4.5, 5.5]}

robots:
  - {id: r1, position: [3.0, 3.0], heading: 45, target: t1}

targets:
  - {id: t1, position: [5.0, 5.0], radius: 0.05}
