# defect: Latin-1 bytes instead of UTF-8
version: 1
name: café
world: {width: 20, height: 20}
