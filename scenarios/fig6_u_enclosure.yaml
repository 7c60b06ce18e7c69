# The paper's Figs. 6-7: ten robots in a U-shaped enclosure, two targets inside U-shaped enclosures.
version: 1
name: "Figs. 6-7: ten robots leave a U-shaped enclosure for two targets inside U-shaped enclosures"
description: |
  What the paper shows: ten robots start inside a U-shaped enclosure and reach two targets, each of which
  sits inside a U-shaped enclosure of its own, past obstacles in between (Fig. 6 the start, Fig. 7 the
  paths); the paper presents it as the modified field working without local minima.

  What RobPath shows: the start enclosure opens away from the targets (to the west) and the target
  enclosures open away from the robots (north and south), so the field alone is not enough: with the
  technique modified, the ten robots come to rest against the back of the start enclosure and none arrives.
  With modified-escape (this file's technique) the robots follow the walls out of the start enclosure,
  pass the pillars and the tilted block, go round the target enclosures to their open sides and all ten
  park at the targets, five at each.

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
  seed: 6

conflicts:
  enabled: true
  priority: closer-to-target

robot_defaults:
  radius: 0.25
  max_speed: 1.0
  max_turn_rate: 120
  sensor_range: 3.0

obstacles:
  - {id: u-start, type: u, center: [12, 20], size: [10, 12], thickness: 0.5, angle: 90}
  - {id: u-north, type: u, center: [48, 30], size: [8, 7], thickness: 0.5, angle: 0}
  - {id: u-south, type: u, center: [48, 10], size: [8, 7], thickness: 0.5, angle: 180}
  - {id: pillar-1, type: circle, center: [26, 28], radius: 1.5}
  - {id: pillar-2, type: circle, center: [27, 12], radius: 1.5}
  - {id: block, type: rect, center: [33, 20], size: [2, 8], angle: 20}
  - {id: pillar-3, type: circle, center: [38, 31], radius: 1.0}

robots:
  - {group: grid, count: 10, area: [11, 16, 16, 24], heading: 0, id_prefix: r}

targets:
  - {id: t-north, position: [48, 29.5], radius: 1.5}
  - {id: t-south, position: [48, 10.5], radius: 1.5}
