# Close range (issue 13), the scored scene: a Kinect on the front of a base, 1.1 m high and level,
# sees a standing person's head only beyond about 1.9 m. People come to 0.6-2 m of it: one walks up
# to it and turns away, one passes beside it, one stands 0.9 m in front of it, two come side by side
# to 1.5 m and part, then the robot follows one at about 1.3 m while another crosses behind.
# Everyone leaves by walking out of the view (nobody vanishes in view).
# Never tuned on: close_range_tuning.yaml (another seed, layout and people) is the tuning scene.
description: Close range - people 0.6-2 m from a front camera (head out of view), then following
seed: 132
frames: 675
rate: 15.0
depth_resolution: qvga
room: {x: [-3.0, 13.0], y: [-4.0, 4.0], height: 3.0}
robot:
  path: [{at: [0.0, 0.0], wait: 33.75}, [7.0, 0.0]]
  speed: 0.6
sensors:
  - {name: camera, mount: [0.15, 0.0, 1.1], tilt: 0.0}
obstacles:
  - {type: cabinet, at: [2.4, -2.1], yaw: 90, size: [0.8, 0.45, 1.9], color: [150, 140, 120]}
  - {type: chair, at: [1.6, 1.7], yaw: 200}
people:
  - id: 1                      # walks up to the robot, waits, turns away
    height: 1.78
    shirt: red
    trousers: denim
    hair: hair_black
    speed: 1.0
    vanish: true
    path: [[5.5, 0.4], {at: [1.0, 0.2], wait: 2.0}, [5.5, -1.2], [5.5, -3.8]]
  - id: 2                      # passes beside the robot
    height: 1.70
    build: 1.1
    shirt: green
    trousers: khaki
    speed: 1.0
    start_time: 2.0
    vanish: true
    path: [[5.0, -0.7], [-1.5, -0.7]]
  - id: 3                      # stands 0.9 m in front of the camera
    height: 1.84
    shirt: blue
    trousers: dark_grey
    hair: hair_blond
    speed: 0.9
    start_time: 11.0
    vanish: true
    path: [[4.0, 2.0], {at: [1.05, 0.0], wait: 5.0}, [4.5, -2.5], [4.5, -3.8]]
  - id: 4                      # side by side with 5 up to 1.5 m, then each to one side
    height: 1.66
    build: 0.9
    shirt: yellow
    trousers: navy
    hair: hair_brown
    skin: skin_dark
    speed: 1.0
    start_time: 20.0
    vanish: true
    path: [[6.0, -0.35], {at: [1.65, -0.35], wait: 2.0}, [1.65, -3.5]]
  - id: 5
    height: 1.75
    shirt: purple
    trousers: black
    sleeves: short
    speed: 1.0
    start_time: 20.0
    vanish: true
    path: [[6.0, 0.35], {at: [1.65, 0.35], wait: 2.0}, [1.65, 3.5]]
  - id: 6                      # comes in from the side, then is followed at about 1.3 m
    height: 1.80
    shirt: orange
    trousers: denim
    hair: hair_black
    speed: 0.6
    start_time: 27.0
    path: [[1.45, -3.0], {at: [1.45, 0.15], wait: 1.5}, [8.5, 0.15]]
  - id: 7                      # crosses behind the followed person
    height: 1.72
    shirt: teal
    trousers: khaki
    speed: 1.0
    start_time: 36.0
    vanish: true
    path: [[5.5, 3.5], [5.5, -3.5]]
