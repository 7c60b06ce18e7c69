version: 1
name: Conflict - head-on swap
description: |
  Two robots swap the ends of a line, (-5, 0) and (5, 0) shifted to (5, 5) and (15, 5), as in the
  paper's Figs. 12-13 ("two robots resolving a conflict"). They start exactly on one line, so the
  field alone gives no sideways push. The Petri net detects the conflict and negotiates exactly once:
  the robot closer to its target wins, the loser stands still (speed 0) while the pair is in Task 4.
  The winner comes to rest in front of the standing loser, the pair is then clear (no closing speed)
  and is released; the robots turn off the line and pass each other. Technique modified-escape.

world:
  width: 20.0
  height: 10.0
  walls: true

technique: modified-escape

sim:
  dt: 0.05
  max_steps: 3000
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
  - {id: a, position: [5.0, 5.0], heading: 0, target: ta}
  - {id: b, position: [15.0, 5.0], heading: 180, target: tb}

targets:
  - {id: ta, position: [15.0, 5.0], radius: 0.3}
  - {id: tb, position: [5.0, 5.0], radius: 0.3}
