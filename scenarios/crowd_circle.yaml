version: 1
name: Circle of 50
description: |
  50 robots 5 m apart on an 80 m circle, each to its antipode: RVO2's Circle example at a fifth of its size
  (robots of 1.5 m at 2 m/s, time step 0.25 s). `robpath bench --crowds circle-50` runs it beside ORCA.

world:
  width: 119.57747154594767
  height: 119.57747154594767
  walls: false

technique: modified-escape

field:
  delta: 1.0
  m: 2.0
  alpha: 1.0
  rho0: 2.0
  n: 2.0
  length_scale: 1.0
  robot_alpha: 1.0
  robot_rho0: 1.0
  robot_vortex: 4.0
  robot_bounded_push: true
  robot_horizon: 1.5

sim:
  dt: 0.25
  max_steps: 1592
  seed: 0

conflicts:
  enabled: true
  priority: closer-to-target
  horizon: 2.0
  margin: null
  give_way: true

robot_defaults:
  radius: 1.5
  max_speed: 2.0
  max_turn_rate: 360.0
  sensor_range: 15.0

obstacles: []

robots:
  - id: r1
    position: [99.57747154594767, 59.78873577297384]
    heading: 180.0
    target: t1
  - id: r2
    position: [99.26372548005845, 64.77558668683635]
    heading: -172.8
    target: t2
  - id: r3
    position: [98.32743524527268, 69.68379198278691]
    heading: -165.6
    target: t3
  - id: r4
    position: [96.78336669790562, 74.43594633128868]
    heading: -158.4
    target: t4
  - id: r5
    position: [94.65587072133104, 78.95710541946633]
    heading: -151.20000000000002
    target: t5
  - id: r6
    position: [91.97849919800407, 83.17596786768982]
    heading: -144.0
    target: t6
  - id: r7
    position: [88.7934758762318, 87.02599969492437]
    heading: -136.8
    target: t7
  - id: r8
    position: [85.15103047643923, 90.44648359935695]
    heading: -129.6
    target: t8
  - id: r9
    position: [81.10860653847256, 93.38347650651664]
    heading: -122.40000000000002
    target: t9
  - id: r10
    position: [76.7299555026605, 95.79066028378303]
    heading: -115.2
    target: t10
  - id: r11
    position: [72.08413131151717, 97.63007220500668]
    heading: -108.00000000000001
    target: t11
  - id: r12
    position: [67.24440138781773, 98.87270364537852]
    heading: -100.80000000000001
    target: t12
  - id: r13
    position: [62.28709116357345, 99.49895756477184]
    heading: -93.60000000000002
    target: t13
  - id: r14
    position: [57.29038038237423, 99.49895756477184]
    heading: -86.39999999999999
    target: t14
  - id: r15
    position: [52.33307015812995, 98.87270364537854]
    heading: -79.2
    target: t15
  - id: r16
    position: [47.49334023443052, 97.63007220500668]
    heading: -72.00000000000001
    target: t16
  - id: r17
    position: [42.84751604328717, 95.79066028378301]
    heading: -64.79999999999998
    target: t17
  - id: r18
    position: [38.4688650074751, 93.38347650651664]
    heading: -57.59999999999998
    target: t18
  - id: r19
    position: [34.42644106950844, 90.44648359935695]
    heading: -50.4
    target: t19
  - id: r20
    position: [30.783995669715893, 87.02599969492437]
    heading: -43.20000000000002
    target: t20
  - id: r21
    position: [27.598972347943594, 83.17596786768982]
    heading: -36.000000000000014
    target: t21
  - id: r22
    position: [24.921600824616625, 78.95710541946633]
    heading: -28.8
    target: t22
  - id: r23
    position: [22.794104848042068, 74.43594633128868]
    heading: -21.600000000000005
    target: t23
  - id: r24
    position: [21.250036300675, 69.68379198278694]
    heading: -14.40000000000003
    target: t24
  - id: r25
    position: [20.31374606588922, 64.77558668683636]
    heading: -7.200000000000012
    target: t25
  - id: r26
    position: [20.0, 59.788735772973844]
    heading: -1.0231815394945442e-14
    target: t26
  - id: r27
    position: [20.31374606588922, 54.80188485911132]
    heading: 7.200000000000007
    target: t27
  - id: r28
    position: [21.250036300674985, 49.89367956316076]
    heading: 14.399999999999991
    target: t28
  - id: r29
    position: [22.79410484804206, 45.141525214659]
    heading: 21.599999999999994
    target: t29
  - id: r30
    position: [24.921600824616625, 40.620366126481336]
    heading: 28.800000000000008
    target: t30
  - id: r31
    position: [27.59897234794358, 36.40150367825788]
    heading: 35.99999999999996
    target: t31
  - id: r32
    position: [30.783995669715875, 32.55147185102332]
    heading: 43.19999999999998
    target: t32
  - id: r33
    position: [34.42644106950844, 29.13098794659071]
    heading: 50.40000000000001
    target: t33
  - id: r34
    position: [38.46886500747513, 26.19399503943101]
    heading: 57.60000000000003
    target: t34
  - id: r35
    position: [42.84751604328719, 23.78681126216464]
    heading: 64.80000000000004
    target: t35
  - id: r36
    position: [47.493340234430505, 21.94739934094099]
    heading: 71.99999999999999
    target: t36
  - id: r37
    position: [52.33307015812995, 20.704767900569138]
    heading: 79.2
    target: t37
  - id: r38
    position: [57.29038038237424, 20.078513981175824]
    heading: 86.4
    target: t38
  - id: r39
    position: [62.28709116357342, 20.078513981175824]
    heading: 93.59999999999998
    target: t39
  - id: r40
    position: [67.2444013878177, 20.704767900569138]
    heading: 100.79999999999998
    target: t40
  - id: r41
    position: [72.08413131151715, 21.947399340940983]
    heading: 108.0
    target: t41
  - id: r42
    position: [76.72995550266046, 23.786811262164633]
    heading: 115.19999999999993
    target: t42
  - id: r43
    position: [81.10860653847257, 26.193995039431023]
    heading: 122.40000000000002
    target: t43
  - id: r44
    position: [85.15103047643922, 29.130987946590704]
    heading: 129.59999999999997
    target: t44
  - id: r45
    position: [88.79347587623178, 32.5514718510233]
    heading: 136.79999999999998
    target: t45
  - id: r46
    position: [91.97849919800407, 36.40150367825785]
    heading: 144.0
    target: t46
  - id: r47
    position: [94.65587072133104, 40.6203661264813]
    heading: 151.19999999999996
    target: t47
  - id: r48
    position: [96.78336669790562, 45.141525214659005]
    heading: 158.4
    target: t48
  - id: r49
    position: [98.32743524527268, 49.89367956316073]
    heading: 165.59999999999997
    target: t49
  - id: r50
    position: [99.26372548005845, 54.801884859111304]
    heading: 172.79999999999998
    target: t50

targets:
  - id: t1
    position: [20.0, 59.78873577297384]
    radius: 0.5
  - id: t2
    position: [20.31374606588922, 54.801884859111325]
    radius: 0.5
  - id: t3
    position: [21.250036300674992, 49.89367956316076]
    radius: 0.5
  - id: t4
    position: [22.794104848042053, 45.141525214659]
    radius: 0.5
  - id: t5
    position: [24.921600824616633, 40.62036612648134]
    radius: 0.5
  - id: t6
    position: [27.5989723479436, 36.40150367825785]
    radius: 0.5
  - id: t7
    position: [30.78399566971588, 32.55147185102331]
    radius: 0.5
  - id: t8
    position: [34.42644106950844, 29.13098794659072]
    radius: 0.5
  - id: t9
    position: [38.46886500747512, 26.19399503943103]
    radius: 0.5
  - id: t10
    position: [42.84751604328717, 23.786811262164647]
    radius: 0.5
  - id: t11
    position: [47.493340234430505, 21.94739934094099]
    radius: 0.5
  - id: t12
    position: [52.33307015812994, 20.704767900569152]
    radius: 0.5
  - id: t13
    position: [57.290380382374224, 20.07851398117583]
    radius: 0.5
  - id: t14
    position: [62.28709116357344, 20.07851398117583]
    radius: 0.5
  - id: t15
    position: [67.24440138781773, 20.704767900569138]
    radius: 0.5
  - id: t16
    position: [72.08413131151715, 21.94739934094099]
    radius: 0.5
  - id: t17
    position: [76.7299555026605, 23.78681126216466]
    radius: 0.5
  - id: t18
    position: [81.10860653847257, 26.19399503943103]
    radius: 0.5
  - id: t19
    position: [85.15103047643923, 29.13098794659072]
    radius: 0.5
  - id: t20
    position: [88.79347587623178, 32.55147185102331]
    radius: 0.5
  - id: t21
    position: [91.97849919800407, 36.40150367825785]
    radius: 0.5
  - id: t22
    position: [94.65587072133104, 40.62036612648134]
    radius: 0.5
  - id: t23
    position: [96.7833666979056, 45.141525214659]
    radius: 0.5
  - id: t24
    position: [98.32743524527268, 49.89367956316073]
    radius: 0.5
  - id: t25
    position: [99.26372548005845, 54.80188485911131]
    radius: 0.5
  - id: t26
    position: [99.57747154594767, 59.78873577297383]
    radius: 0.5
  - id: t27
    position: [99.26372548005845, 64.77558668683636]
    radius: 0.5
  - id: t28
    position: [98.32743524527268, 69.68379198278691]
    radius: 0.5
  - id: t29
    position: [96.78336669790562, 74.43594633128868]
    radius: 0.5
  - id: t30
    position: [94.65587072133104, 78.95710541946633]
    radius: 0.5
  - id: t31
    position: [91.9784991980041, 83.17596786768979]
    radius: 0.5
  - id: t32
    position: [88.7934758762318, 87.02599969492435]
    radius: 0.5
  - id: t33
    position: [85.15103047643923, 90.44648359935697]
    radius: 0.5
  - id: t34
    position: [81.10860653847254, 93.38347650651667]
    radius: 0.5
  - id: t35
    position: [76.72995550266049, 95.79066028378304]
    radius: 0.5
  - id: t36
    position: [72.08413131151717, 97.63007220500668]
    radius: 0.5
  - id: t37
    position: [67.24440138781773, 98.87270364537854]
    radius: 0.5
  - id: t38
    position: [62.287091163573436, 99.49895756477184]
    radius: 0.5
  - id: t39
    position: [57.29038038237425, 99.49895756477184]
    radius: 0.5
  - id: t40
    position: [52.33307015812997, 98.87270364537854]
    radius: 0.5
  - id: t41
    position: [47.49334023443052, 97.63007220500668]
    radius: 0.5
  - id: t42
    position: [42.847516043287214, 95.79066028378304]
    radius: 0.5
  - id: t43
    position: [38.4688650074751, 93.38347650651664]
    radius: 0.5
  - id: t44
    position: [34.426441069508456, 90.44648359935697]
    radius: 0.5
  - id: t45
    position: [30.783995669715893, 87.02599969492437]
    radius: 0.5
  - id: t46
    position: [27.5989723479436, 83.17596786768982]
    radius: 0.5
  - id: t47
    position: [24.921600824616633, 78.95710541946637]
    radius: 0.5
  - id: t48
    position: [22.794104848042053, 74.43594633128868]
    radius: 0.5
  - id: t49
    position: [21.250036300674992, 69.68379198278694]
    radius: 0.5
  - id: t50
    position: [20.31374606588922, 64.77558668683636]
    radius: 0.5
