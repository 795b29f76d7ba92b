# The architecture benchmark's scene (test/tooling/scripts/benchmark_architecture): one static sensor and five
# people in view the whole time, at 2.6 to 6.6 m and spread across the image so that nobody hides
# anyone, walking slowly or standing. It loads the detector with five people per frame, as the
# bandwidth target of Table 1 is stated ("/detector/output at most 0.1 MB/s with five people at 30 Hz").
description: Benchmark scene - five people in one sensor's view, no occlusions, static robot
seed: 5
frames: 90
rate: 30.0
depth_resolution: qvga
room: {x: [-2.0, 10.0], y: [-4.5, 4.5], height: 3.0}
robot:
  pose: [0.0, 0.0, 0.0]
sensors:
  - {name: camera, mount: [0.1, 0.0, 1.15], tilt: 5.0}
people:
  - id: 1
    height: 1.78
    shirt: red
    trousers: denim
    hair: hair_black
    speed: 0.1
    path: [[2.6, 1.05], [2.6, 0.85]]
  - id: 2
    height: 1.66
    build: 0.9
    shirt: yellow
    trousers: black
    hair: hair_blond
    skin: skin_light
    speed: 0.12
    path: [[3.4, -0.4], [3.4, -0.75]]
  - id: 3
    height: 1.82
    build: 1.1
    shirt: navy
    trousers: khaki
    path: [[4.4, 0.6]]
    facing: 180
  - id: 4
    height: 1.70
    shirt: green
    trousers: dark_grey
    hair: hair_brown
    speed: 0.07
    path: [[5.6, -2.2], [5.6, -2.0]]
  - id: 5
    height: 1.60
    build: 0.85
    shirt: orange
    trousers: navy
    hair: hair_brown
    path: [[6.6, 0.2]]
    facing: 200
