version: 1
name: Conflict - ring of 20 robots swapping to antipodes
description: |
  Twenty robots stand on a ring of radius 8 m around (15, 15) and each heads for the diametrically
  opposite point, so all of them converge on the centre. Many pairs negotiate and robots near a pair
  wait (Task 6); the waits-for graph stays acyclic and every robot arrives. Technique modified-escape.

world:
  width: 30.0
  height: 30.0
  walls: true

technique: modified-escape

sim:
  dt: 0.05
  max_steps: 12000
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

robots:
  - {id: r01, position: [23.0000, 15.0000], heading: 180.0, target: t11}
  - {id: r02, position: [22.6085, 17.4721], heading: 198.0, target: t12}
  - {id: r03, position: [21.4721, 19.7023], heading: 216.0, target: t13}
  - {id: r04, position: [19.7023, 21.4721], heading: 234.0, target: t14}
  - {id: r05, position: [17.4721, 22.6085], heading: 252.0, target: t15}
  - {id: r06, position: [15.0000, 23.0000], heading: 270.0, target: t16}
  - {id: r07, position: [12.5279, 22.6085], heading: 288.0, target: t17}
  - {id: r08, position: [10.2977, 21.4721], heading: 306.0, target: t18}
  - {id: r09, position: [8.5279, 19.7023], heading: 324.0, target: t19}
  - {id: r10, position: [7.3915, 17.4721], heading: 342.0, target: t20}
  - {id: r11, position: [7.0000, 15.0000], heading: 0.0, target: t01}
  - {id: r12, position: [7.3915, 12.5279], heading: 18.0, target: t02}
  - {id: r13, position: [8.5279, 10.2977], heading: 36.0, target: t03}
  - {id: r14, position: [10.2977, 8.5279], heading: 54.0, target: t04}
  - {id: r15, position: [12.5279, 7.3915], heading: 72.0, target: t05}
  - {id: r16, position: [15.0000, 7.0000], heading: 90.0, target: t06}
  - {id: r17, position: [17.4721, 7.3915], heading: 108.0, target: t07}
  - {id: r18, position: [19.7023, 8.5279], heading: 126.0, target: t08}
  - {id: r19, position: [21.4721, 10.2977], heading: 144.0, target: t09}
  - {id: r20, position: [22.6085, 12.5279], heading: 162.0, target: t10}

targets:
  - {id: t01, position: [23.0000, 15.0000], radius: 0.3}
  - {id: t02, position: [22.6085, 17.4721], radius: 0.3}
  - {id: t03, position: [21.4721, 19.7023], radius: 0.3}
  - {id: t04, position: [19.7023, 21.4721], radius: 0.3}
  - {id: t05, position: [17.4721, 22.6085], radius: 0.3}
  - {id: t06, position: [15.0000, 23.0000], radius: 0.3}
  - {id: t07, position: [12.5279, 22.6085], radius: 0.3}
  - {id: t08, position: [10.2977, 21.4721], radius: 0.3}
  - {id: t09, position: [8.5279, 19.7023], radius: 0.3}
  - {id: t10, position: [7.3915, 17.4721], radius: 0.3}
  - {id: t11, position: [7.0000, 15.0000], radius: 0.3}
  - {id: t12, position: [7.3915, 12.5279], radius: 0.3}
  - {id: t13, position: [8.5279, 10.2977], radius: 0.3}
  - {id: t14, position: [10.2977, 8.5279], radius: 0.3}
  - {id: t15, position: [12.5279, 7.3915], radius: 0.3}
  - {id: t16, position: [15.0000, 7.0000], radius: 0.3}
  - {id: t17, position: [17.4721, 7.3915], radius: 0.3}
  - {id: t18, position: [19.7023, 8.5279], radius: 0.3}
  - {id: t19, position: [21.4721, 10.2977], radius: 0.3}
  - {id: t20, position: [22.6085, 12.5279], radius: 0.3}
