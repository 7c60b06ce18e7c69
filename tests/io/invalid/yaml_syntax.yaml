# defect: unclosed flow mapping
version: 1
world: {width: 20, height: 20
name: broken
