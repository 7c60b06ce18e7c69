# defect: a version from the future
version: 2
world: {width: 20, height: 20}
