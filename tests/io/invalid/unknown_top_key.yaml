# defect: a misspelt section
version: 1
world: {width: 20, height: 20}
techniqe: classic
