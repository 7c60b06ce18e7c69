# defect: the version as text
version: '1'
world: {width: 20, height: 20}
