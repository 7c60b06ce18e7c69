# defect: the document is a list
- version: 1
- world: {width: 20, height: 20}
