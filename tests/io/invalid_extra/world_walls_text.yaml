# defect: walls as text
version: 1
world:
  width: 20
  height: 20
  walls: 'yes'
