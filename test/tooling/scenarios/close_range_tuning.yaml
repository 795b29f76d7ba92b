# Tuning scene of the close-range (truncated-person) detection and tracking (issue 13): the same
# kinds of approach as close_range.yaml, with another seed, other people and another layout. The
# truncated-person check and its evidence were tuned on it (and on the gtest frames); it is never
# scored.
description: Tuning only - people 0.6-2 m from a front camera (head out of view), then following
seed: 131
frames: 600
rate: 15.0
depth_resolution: qvga
room: {x: [-3.0, 12.0], y: [-4.0, 4.0], height: 3.0}
robot:
  path: [{at: [0.0, 0.0], wait: 30.7}, [6.0, 0.0]]
  speed: 0.6
sensors:
  - {name: camera, mount: [0.15, 0.0, 1.1], tilt: 0.0}
obstacles:
  - {type: cabinet, at: [2.0, 1.9], yaw: 270, size: [0.6, 0.45, 1.95], color: [120, 110, 100]}
  - {type: chair, at: [1.4, -1.5], yaw: 30}
people:
  - id: 1
    height: 1.72
    shirt: dark_red
    trousers: black
    speed: 1.1
    vanish: true
    path: [[5.0, -0.3], {at: [0.95, -0.1], wait: 2.0}, [5.0, 1.0], [5.0, 3.8]]
  - id: 2
    height: 1.82
    shirt: white
    trousers: navy
    speed: 1.0
    start_time: 1.0
    vanish: true
    path: [[5.0, 0.6], [-1.5, 0.6]]
  - id: 3
    height: 1.68
    build: 1.2
    shirt: olive
    trousers: denim
    speed: 0.9
    start_time: 10.0
    vanish: true
    path: [[4.0, -2.0], {at: [0.95, 0.1], wait: 5.0}, [4.5, 2.5], [4.5, 3.8]]
  - id: 4
    height: 1.80
    shirt: light_blue
    trousers: khaki
    speed: 1.0
    start_time: 18.0
    vanish: true
    path: [[6.0, 0.3], {at: [1.4, 0.3], wait: 2.0}, [1.4, 3.5]]
  - id: 5
    height: 1.62
    build: 0.85
    shirt: pink
    trousers: dark_grey
    speed: 1.0
    start_time: 18.0
    vanish: true
    path: [[6.0, -0.3], {at: [1.4, -0.3], wait: 2.0}, [1.4, -3.5]]
  - id: 6
    height: 1.76
    shirt: green
    trousers: black
    speed: 0.6
    start_time: 24.0
    path: [[1.3, 3.0], {at: [1.3, -0.1], wait: 1.5}, [7.5, -0.1]]
