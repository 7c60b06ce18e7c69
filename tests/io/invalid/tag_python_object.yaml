# defect: a tag that would build a Python object
version: 1
name: !!python/object/apply:os.system ['echo hi']
world: {width: 20, height: 20}
