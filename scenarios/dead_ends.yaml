version: 1
name: Escape from dead ends
description: |
  Fifteen robots start inside three dead ends that open away from the one target, as in the paper's Fig. 8:
  two U-shaped obstacles (one repulsive term each) and a rectangular dead end built from three rectangles
  (three terms). The field alone leaves every robot at rest inside its dead end; modified-escape follows the
  walls out and brings all fifteen to the target, whose radius leaves room for all of them to park.

world:
  width: 60.0
  height: 40.0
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
  max_steps: 12000
  seed: 8

conflicts:
  enabled: true
  priority: closer-to-target

robot_defaults:
  radius: 0.25
  max_speed: 1.0
  max_turn_rate: 120
  sensor_range: 3.0

obstacles:
  - {id: u-north, type: u, center: [14, 30], size: [8, 6], thickness: 0.5, angle: 90}
  - {id: u-south, type: u, center: [14, 10], size: [8, 6], thickness: 0.5, angle: 90}
  - {id: box-back, type: rect, center: [32, 20], size: [0.5, 8], angle: 0}
  - {id: box-top, type: rect, center: [28.25, 23.75], size: [7, 0.5], angle: 0}
  - {id: box-bottom, type: rect, center: [28.25, 16.25], size: [7, 0.5], angle: 0}

robots:
  - {id: n1, position: [15.3, 27.8], heading: 0}
  - {id: n2, position: [15.3, 30.0], heading: 0}
  - {id: n3, position: [15.3, 32.2], heading: 0}
  - {id: n4, position: [13.3, 28.9], heading: 0}
  - {id: n5, position: [13.3, 31.1], heading: 0}
  - {id: s1, position: [15.3, 7.8], heading: 0}
  - {id: s2, position: [15.3, 10.0], heading: 0}
  - {id: s3, position: [15.3, 12.2], heading: 0}
  - {id: s4, position: [13.3, 8.9], heading: 0}
  - {id: s5, position: [13.3, 11.1], heading: 0}
  - {id: b1, position: [30.5, 18.0], heading: 0}
  - {id: b2, position: [30.5, 20.0], heading: 0}
  - {id: b3, position: [30.5, 22.0], heading: 0}
  - {id: b4, position: [28.5, 19.0], heading: 0}
  - {id: b5, position: [28.5, 21.0], heading: 0}

targets:
  - {id: t1, position: [50, 20], radius: 3.0}
