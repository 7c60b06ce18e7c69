# defect: loop as text
version: 1
world: {width: 20, height: 20}
obstacles:
  - type: circle
    center: [5, 5]
    radius: 1
    motion:
      path: [[5, 5], [9, 5]]
      speed: 0.5
      loop: always
