# defect: no version
name: no version
world: {width: 20, height: 20}
