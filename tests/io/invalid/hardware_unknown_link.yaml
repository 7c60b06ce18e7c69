# defect: the hardware link is not one RobPath speaks (udp or rosbridge)
version: 1
world: {width: 20, height: 20}
hardware:
  link: ros
