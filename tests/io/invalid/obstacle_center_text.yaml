# defect: a centre that is a word
version: 1
world: {width: 20, height: 20}
obstacles:
  - {type: rect, center: [5, 5], size: [1, 1]}
  - {type: circle, center: [10, 10], radius: 1}
  - {type: point, position: [3, 3]}
  - type: rect
    center: north
    size: [2, 2]
