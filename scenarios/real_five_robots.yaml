version: 1
name: Five real robots
description: |
  Five robots cross an 8 m x 6 m room past a pillar, each to its own target. Run it on robots that speak the
  UDP protocol of docs/hardware.md, or on emulated ones:
    robpath emulate scenarios/real_five_robots.yaml --latency 100 --loss 0.1 --noise 0.01
    robpath real scenarios/real_five_robots.yaml

world: {width: 8.0, height: 6.0, walls: true}
technique: modified-escape

sim: {dt: 0.05, max_steps: 1200, seed: 0}

robot_defaults: {radius: 0.25, max_speed: 1.0, max_turn_rate: 120, sensor_range: 3.0}

obstacles:
  - {id: pillar, type: circle, center: [4.0, 3.0], radius: 0.3}

robots:
  - {id: r1, position: [1.5, 1.0], heading: 0, target: t1}
  - {id: r2, position: [1.5, 2.0], heading: 0, target: t2}
  - {id: r3, position: [1.5, 3.0], heading: 0, target: t3}
  - {id: r4, position: [1.5, 4.0], heading: 0, target: t4}
  - {id: r5, position: [1.5, 5.0], heading: 0, target: t5}

targets:
  - {id: t1, position: [6.5, 1.0], radius: 0.4}
  - {id: t2, position: [6.5, 2.0], radius: 0.4}
  - {id: t3, position: [6.5, 3.0], radius: 0.4}
  - {id: t4, position: [6.5, 4.0], radius: 0.4}
  - {id: t5, position: [6.5, 5.0], radius: 0.4}

hardware:
  link: udp
  bind: "127.0.0.1:47800"     # for robots on the network: this machine's address on the robots' network
  pose_timeout: 0.6           # [s] a robot silent this long is lost: a static obstacle until it speaks again
  watchdog: 0.5               # [s] robots stop by themselves after this long without a command
  latency: 0.25               # [s] round trip predicted away; 0.25 fits the emulator at --latency 100
  key_file: real_five_robots.key   # the shared key datagrams are signed with; this one is public, an example:
                                   # make your own for real robots (see docs/hardware.md, Trust and networks)
