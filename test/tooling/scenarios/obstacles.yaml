# Paper test sequence 3: a robot driving forward through a room with obstacles (boxes, chairs, a
# whiteboard, poles, a cabinet, a coat rack with coats); people pass 0.05 m from a pole and a box,
# one stands next to the coat rack, one walks behind a free-standing cabinet (full occlusion).
description: Moving robot, obstacles and complex trajectories (paper sequence 3)
seed: 3
frames: 750
rate: 30.0
depth_resolution: qvga
room: {x: [-3.0, 22.0], y: [-4.5, 4.5], height: 3.0}
robot:
  path: [[0.0, 0.0], [7.5, 0.0]]
  speed: 0.3
sensors:
  - {name: camera, mount: [0.1, 0.0, 1.15], tilt: 5.0}
obstacles:
  - {type: pole, at: [8.0, -1.5], radius: 0.10, height: 3.0}
  - {type: pole, at: [15.0, 2.2], radius: 0.22, height: 3.0, color: [200, 195, 185]}
  - {type: coat_rack, at: [6.5, 2.0], coats: [navy, dark_red, khaki, dark_grey]}
  - {type: box, at: [5.0, -2.6], size: [0.62, 0.5, 0.5]}
  - {type: box, at: [4.9, -3.3], yaw: 15, size: [0.5, 0.4, 0.45], color: [150, 120, 90]}
  - {type: cabinet, at: [12.0, 1.5], size: [0.5, 1.2, 1.9], color: [130, 135, 145]}
  - {type: whiteboard, at: [11.5, -3.2], yaw: 0, size: [1.8, 1.2]}
  - {type: chair, at: [3.5, 3.6], yaw: -90}
  - {type: chair, at: [15.5, -3.6], yaw: 120, color: [120, 40, 40]}
  - {type: table, at: [17.5, 3.9], size: [1.4, 0.6, 0.75]}
  - {type: cabinet, at: [9.5, 4.2], size: [1.6, 0.5, 1.1]}
people:
  - id: 1
    height: 1.80
    shirt: light_blue
    trousers: denim
    hair: hair_black
    speed: 0.55
    path: [[3.0, -1.128], [15.0, -1.128]]
  - id: 2
    height: 1.72
    shirt: red
    trousers: black
    hair: hair_brown
    speed: 0.7
    start_time: 13.5
    curve: true
    path: [[13.2, 4.1], [13.2, 0.0], [11.5, -1.9], [9.0, -2.4], [6.0, -3.9]]
  - id: 3
    height: 1.64
    build: 0.9
    shirt: carpet
    trousers: dark_grey
    hair: hair_blond
    skin: skin_light
    speed: 0.8
    curve: true
    facing: 180
    path: [{at: [6.5, 1.383], wait: 10.0}, [9.0, 0.6], [12.5, 3.2], [16.0, 1.0], [19.0, 0.5]]
  - id: 4
    height: 1.76
    build: 1.1
    shirt: green
    trousers: khaki
    sleeves: short
    skin: skin_dark
    speed: 1.0
    start_time: 2.0
    vanish: true
    path: [[5.6, 4.0], [5.6, -4.0]]
  - id: 5
    height: 1.86
    build: 1.15
    shirt: yellow
    trousers: navy
    hair: hair_grey
    speed: 1.0
    start_time: 5.0
    curve: true
    vanish: true
    path: [[19.0, 2.9], [15.0, 3.15], [12.5, 2.9], [10.5, 3.25], [8.0, 3.4], [5.5, 4.0]]
