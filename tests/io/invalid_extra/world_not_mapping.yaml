# defect: world as a list
version: 1
world: [20, 20]
