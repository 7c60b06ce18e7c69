version: 1
name: Conflict - three robots at 120 degrees
description: |
  Three robots start 5 m from (10, 10) at 120 degree spacing and each heads for the far side of the
  circle, so all three converge on the centre together. One pair negotiates (Task 4) and the third
  robot, near that pair, gets the lowest priority and waits as a static obstacle (Task 6), as in the
  paper. When the pair is resolved the waiter resumes; all three arrive. Technique modified-escape.

world:
  width: 20.0
  height: 20.0
  walls: true

technique: modified-escape

sim:
  dt: 0.05
  max_steps: 4000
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
  - {id: top, position: [10.0, 15.0], heading: 270, target: t-bottom}
  - {id: left, position: [5.6699, 7.5], heading: 30, target: t-right}
  - {id: right, position: [14.3301, 7.5], heading: 150, target: t-left}

targets:
  - {id: t-bottom, position: [10.0, 5.0], radius: 0.3}
  - {id: t-right, position: [14.3301, 12.5], radius: 0.3}
  - {id: t-left, position: [5.6699, 12.5], radius: 0.3}
