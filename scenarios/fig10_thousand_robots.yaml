# The paper's Figs. 10-11: one thousand robots among obstacles, several targets.
version: 1
name: "Figs. 10-11: one thousand robots among obstacles"
description: |
  What the paper shows: one thousand robots, each dragged toward its nearest target, finding their way
  among obstacles (Fig. 10 the start, Fig. 11 the end), as evidence that the method scales.

  What RobPath shows: 1000 disc robots (radius 0.15 m), placed at random (from sim.seed) in four bands,
  reach the nearest of 18 targets laid out in three rows, past pillars, tilted bars and L-shaped walls.
  Arrived robots park where they enter a target's circle and become static obstacles, so each target
  fills from its rim: a circle of radius 7.5 m holds about 80 robots on its rim and no target is assigned
  more than about 70 (the band counts balance the rows). With smaller circles the rims fill up and the last
  robots wait outside forever. The run is headless in well under a minute; the Petri net resolves the
  crowding at the rims and the escape layer walks robots along the parked crowd to the remaining gaps.

world:
  width: 200.0
  height: 120.0
  walls: true

technique: modified-escape

field:
  delta: 1.0
  m: 2
  alpha: 1.0
  rho0: 1.5
  n: 2
  length_scale: 1.0
  robot_alpha: 1.0
  robot_rho0: 0.3

sim:
  dt: 0.05
  max_steps: 8000
  seed: 10

conflicts:
  enabled: true
  priority: closer-to-target

robot_defaults:
  radius: 0.15
  max_speed: 1.0
  max_turn_rate: 180
  sensor_range: 3.0

obstacles:
  - {type: circle, center: [33.3, 40], radius: 1.5}
  - {type: circle, center: [66.7, 40], radius: 1.5}
  - {type: circle, center: [100.0, 40], radius: 1.5}
  - {type: circle, center: [133.3, 40], radius: 1.5}
  - {type: circle, center: [166.7, 40], radius: 1.5}
  - {type: circle, center: [33.3, 80], radius: 1.5}
  - {type: circle, center: [66.7, 80], radius: 1.5}
  - {type: circle, center: [100.0, 80], radius: 1.5}
  - {type: circle, center: [133.3, 80], radius: 1.5}
  - {type: circle, center: [166.7, 80], radius: 1.5}
  - {type: rect, center: [33.3, 20], size: [2, 10], angle: 15}
  - {type: l, center: [66.7, 20], size: [6, 8], thickness: 0.8, angle: 180}
  - {type: rect, center: [100.0, 20], size: [2, 10], angle: 15}
  - {type: l, center: [133.3, 20], size: [6, 8], thickness: 0.8, angle: 0}
  - {type: rect, center: [166.7, 20], size: [2, 10], angle: 15}
  - {type: l, center: [33.3, 60], size: [6, 8], thickness: 0.8, angle: 90}
  - {type: rect, center: [66.7, 60], size: [2, 10], angle: -15}
  - {type: l, center: [100.0, 60], size: [6, 8], thickness: 0.8, angle: 270}
  - {type: rect, center: [133.3, 60], size: [2, 10], angle: -15}
  - {type: l, center: [166.7, 60], size: [6, 8], thickness: 0.8, angle: 90}
  - {type: rect, center: [33.3, 100], size: [2, 10], angle: 15}
  - {type: l, center: [66.7, 100], size: [6, 8], thickness: 0.8, angle: 180}
  - {type: rect, center: [100.0, 100], size: [2, 10], angle: 15}
  - {type: l, center: [133.3, 100], size: [6, 8], thickness: 0.8, angle: 0}
  - {type: rect, center: [166.7, 100], size: [2, 10], angle: 15}

robots:
  - {group: random, count: 200, area: [2, 2, 198, 10], id_prefix: a}
  - {group: random, count: 300, area: [2, 30, 198, 50], id_prefix: b}
  - {group: random, count: 300, area: [2, 70, 198, 90], id_prefix: c}
  - {group: random, count: 200, area: [2, 110, 198, 118], id_prefix: d}

targets:
  - {id: t1, position: [16.7, 20.0], radius: 7.5}
  - {id: t2, position: [50.0, 20.0], radius: 7.5}
  - {id: t3, position: [83.3, 20.0], radius: 7.5}
  - {id: t4, position: [116.7, 20.0], radius: 7.5}
  - {id: t5, position: [150.0, 20.0], radius: 7.5}
  - {id: t6, position: [183.3, 20.0], radius: 7.5}
  - {id: t7, position: [16.7, 60.0], radius: 7.5}
  - {id: t8, position: [50.0, 60.0], radius: 7.5}
  - {id: t9, position: [83.3, 60.0], radius: 7.5}
  - {id: t10, position: [116.7, 60.0], radius: 7.5}
  - {id: t11, position: [150.0, 60.0], radius: 7.5}
  - {id: t12, position: [183.3, 60.0], radius: 7.5}
  - {id: t13, position: [16.7, 100.0], radius: 7.5}
  - {id: t14, position: [50.0, 100.0], radius: 7.5}
  - {id: t15, position: [83.3, 100.0], radius: 7.5}
  - {id: t16, position: [116.7, 100.0], radius: 7.5}
  - {id: t17, position: [150.0, 100.0], radius: 7.5}
  - {id: t18, position: [183.3, 100.0], radius: 7.5}
