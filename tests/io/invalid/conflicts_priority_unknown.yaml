# defect: a misspelt priority rule
version: 1
world: {width: 20, height: 20}
conflicts:
  priority: closest-to-target
