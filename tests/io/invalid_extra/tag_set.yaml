# defect: a standard but unsupported tag
version: 1
world: {width: 20, height: 20}
obstacles: !!set {a, b}
