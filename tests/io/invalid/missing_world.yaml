# defect: no world
version: 1
name: nowhere
