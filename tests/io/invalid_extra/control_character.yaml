# defect: a control character in a name
version: 1
name: bell
world: {width: 20, height: 20}
