# defect: a technique that is a number
version: 1
world: {width: 20, height: 20}
technique: 3
