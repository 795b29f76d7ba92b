# A hall with a shiny floor that returns no depth (NaN where the floor is seen, RGB unchanged): the
# only level planes in the depth are table tops and a sideboard, which RANSAC would take for the
# floor. Three people walk among them, from a static robot, 2.5 s. Ground estimation must say that no
# floor is visible instead of publishing a table's plane; with tf the detector still finds the people.
description: Shiny floor without depth, tables and a sideboard, 3 people walking (75 frames)
seed: 41
frames: 75
rate: 30.0
depth_resolution: qvga
room: {x: [-2.0, 12.0], y: [-4.0, 4.0], height: 3.0, floor_depth: false}
robot:
  pose: [0.0, 0.0, 0.0]
sensors:
  - {name: camera, mount: [0.1, 0.0, 1.15], tilt: 5.0}
obstacles:
  - {type: table, at: [2.6, 1.3], size: [1.6, 1.0, 0.75]}
  - {type: table, at: [3.2, -1.5], yaw: 10, size: [1.4, 0.9, 0.72], color: [170, 170, 165]}
  - {type: cabinet, at: [7.5, 2.6], size: [2.0, 0.5, 0.9], color: wood}
  - {type: table, at: [6.8, -2.2], size: [1.8, 0.9, 0.76]}
people:
  - id: 1
    height: 1.80
    shirt: red
    trousers: denim
    hair: hair_black
    speed: 1.1
    path: [[4.6, 2.0], [4.6, -1.0]]
  - id: 2
    height: 1.66
    build: 0.9
    shirt: blue
    trousers: black
    hair: hair_blond
    skin: skin_light
    speed: 0.9
    path: [[6.0, -0.8], [5.8, 1.4]]
  - id: 3
    height: 1.74
    build: 1.1
    shirt: green
    trousers: khaki
    speed: 0.8
    path: [[8.2, 0.8], [7.2, -0.6]]
