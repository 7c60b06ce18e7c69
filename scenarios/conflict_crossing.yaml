version: 1
name: Conflict - 90 degree crossing
description: |
  Two robots cross at right angles: one from (5, 10) to (15, 10), the other from (10, 5) to (10, 15);
  both would reach the crossing point at the same time. The Petri net pairs them: the winner keeps
  going while the loser stops (Task 4), which removes the predicted collision; the pair is released
  and the field steers them past each other. Technique modified-escape.

world:
  width: 20.0
  height: 20.0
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
  - {id: east, position: [5.0, 10.0], heading: 0, target: t-east}
  - {id: north, position: [10.0, 5.0], heading: 90, target: t-north}

targets:
  - {id: t-east, position: [15.0, 10.0], radius: 0.3}
  - {id: t-north, position: [10.0, 15.0], radius: 0.3}
