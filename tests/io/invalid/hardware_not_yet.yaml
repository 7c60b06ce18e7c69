# defect: hardware is not a recognised key yet
version: 1
world: {width: 20, height: 20}
hardware:
  link: ros
