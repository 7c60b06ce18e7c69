# defect: a merge key
version: 1
size: &sz {width: 20}
world:
  <<: *sz
  height: 20
