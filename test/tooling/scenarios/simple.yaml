# Paper test sequence 1: a robot driving forward at 0.3 m/s, no obstacles, people on straight lines
# (walking ahead of the robot, towards it and past it, across its path).
description: Moving robot, no obstacles, straight trajectories (paper sequence 1)
seed: 1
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
    height: 1.78
    shirt: red
    trousers: denim
    hair: hair_black
    speed: 0.45
    path: [[3.0, 0.6], [14.0, 0.6]]
  - id: 2
    height: 1.68
    build: 0.9
    shirt: yellow
    trousers: black
    hair: hair_blond
    skin: skin_light
    speed: 0.9
    vanish: true
    path: [[17.0, -1.3], [2.0, -1.3]]
  - id: 3
    height: 1.85
    build: 1.15
    shirt: teal
    trousers: khaki
    sleeves: short
    skin: skin_dark
    speed: 0.7
    start_time: 3.0
    vanish: true
    path: [[9.0, 3.8], [9.0, -3.8]]
  - id: 4
    height: 1.62
    build: 0.85
    shirt: carpet
    trousers: navy
    hair: hair_brown
    speed: 0.6
    start_time: 10.0
    path: [[6.0, -0.5], [16.0, -0.5]]
  - id: 5
    height: 1.74
    shirt: white
    trousers: dark_grey
    hair: hair_grey
    speed: 1.0
    start_time: 13.0
    vanish: true
    path: [[18.5, 1.8], [5.0, 1.8]]
