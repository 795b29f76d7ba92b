# Paper test sequence 2: a robot driving forward, no obstacles, people on curved paths with
# interactions: two walking side by side with a 0.2 m gap, one crossing in front of them (full
# occlusion), one standing still then walking a curve, one coming towards the robot on a curve
# through the group, one overtaking the robot from behind (entering the view) and walking away.
description: Moving robot, no obstacles, complex trajectories and interactions (paper sequence 2)
seed: 2
frames: 750
rate: 30.0
depth_resolution: qvga
room: {x: [-3.0, 22.0], y: [-4.5, 4.5], height: 3.0}
robot:
  path: [[0.0, 0.0], [7.5, 0.0]]
  speed: 0.3
sensors:
  - {name: camera, mount: [0.1, 0.0, 1.15], tilt: 5.0}
people:
  - id: 1
    height: 1.80
    shirt: blue
    trousers: khaki
    hair: hair_black
    speed: 0.5
    curve: true
    path: [[3.0, 0.33], [8.5, 0.33], [10.0, 0.33], [12.5, 1.2], [14.5, 2.6], [17.0, 3.2]]
  - id: 2
    height: 1.66
    build: 0.9
    shirt: carpet
    trousers: black
    hair: hair_brown
    skin: skin_light
    speed: 0.5
    path: [[3.0, -0.33], [15.5, -0.33]]
  - id: 3
    height: 1.75
    build: 1.1
    shirt: orange
    trousers: denim
    sleeves: short
    skin: skin_medium
    speed: 1.0
    start_time: 4.0
    vanish: true
    path: [[5.0, -4.0], [5.5, 4.0]]
  - id: 4
    height: 1.70
    shirt: purple
    trousers: dark_grey
    hair: hair_blond
    speed: 0.8
    curve: true
    path: [{at: [9.5, -2.0], wait: 3.0}, [11.0, -0.8], [12.5, 1.0], [13.5, -1.5], [16.5, -2.5]]
    facing: 180
  - id: 5
    height: 1.88
    build: 1.2
    shirt: green
    trousers: navy
    hair: hair_grey
    speed: 1.0
    start_time: 3.0
    curve: true
    vanish: true
    path: [[19.0, 2.6], [14.0, 1.8], [10.5, -1.2], [7.5, -2.8], [5.0, -4.1]]
  - id: 6
    height: 1.76
    shirt: dark_red
    trousers: beige
    speed: 1.1
    start_time: 8.0
    path: [[1.0, -1.3], [19.5, -1.3]]
