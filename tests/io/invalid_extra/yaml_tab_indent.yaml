# defect: a tab used for indentation
version: 1
world: {width: 20, height: 20}
sim:
	dt: 0.1
