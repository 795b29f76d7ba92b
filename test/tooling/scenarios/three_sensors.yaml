# The RGB-D People Dataset setup: a static rig of three Kinects mounted vertically (portrait,
# 480x640 images) side by side, yawed so that their views are adjacent and do not overlap
# (49.1 degrees each), looking into a hall where people cross from one view into the next.
description: Static rig, three portrait sensors with adjacent views (RGB-D People Dataset setup)
seed: 4
frames: 450
rate: 30.0
depth_resolution: qvga
room: {x: [-1.5, 14.0], y: [-9.0, 9.0], height: 3.5}
robot:
  pose: [0.0, 0.0, 0.0]
sensors:
  - {name: cam1, mount: [0.05, 0.08, 1.1], yaw: 49.5, tilt: 0.0, orientation: portrait}
  - {name: cam2, mount: [0.05, 0.0, 1.1], yaw: 0.0, tilt: 0.0, orientation: portrait}
  - {name: cam3, mount: [0.05, -0.08, 1.1], yaw: -49.5, tilt: 0.0, orientation: portrait}
people:
  - id: 1
    height: 1.78
    shirt: red
    trousers: denim
    speed: 1.1
    path: [[2.2, 7.5], [6.5, -0.5], [3.0, -7.5]]
    curve: true
  - id: 2
    height: 1.66
    build: 0.9
    shirt: carpet
    trousers: black
    hair: hair_blond
    skin: skin_light
    speed: 0.9
    path: [[9.0, -4.0], [3.5, 1.5], [2.5, 6.0]]
    curve: true
  - id: 3
    height: 1.82
    build: 1.1
    shirt: navy
    trousers: khaki
    speed: 1.0
    start_time: 2.0
    path: [[6.0, 7.5], [6.0, -7.5]]
  - id: 4
    height: 1.70
    shirt: green
    trousers: dark_grey
    hair: hair_black
    speed: 1.0
    start_time: 2.0
    path: [[6.66, 7.5], [6.66, -7.5]]
  - id: 5
    height: 1.60
    build: 0.85
    shirt: pink
    trousers: navy
    hair: hair_brown
    facing: 200
    path: [{at: [4.0, 3.2], wait: 9.0}, [2.5, -3.0], [1.5, -6.5]]
    speed: 0.8
