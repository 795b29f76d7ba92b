# A two-second scenario for tests and CI: a static robot, three people, one crossing in front of
# another (a full occlusion), one standing by a pole and a coat rack.
description: Short CI scenario - 3 people, one crossing, static robot, a few obstacles
seed: 11
frames: 60
rate: 30.0
depth_resolution: qvga
room: {x: [-2.0, 12.0], y: [-4.0, 4.0], height: 3.0}
robot:
  pose: [0.0, 0.0, 0.0]
sensors:
  - {name: camera, mount: [0.1, 0.0, 1.15], tilt: 5.0}
obstacles:
  - {type: pole, at: [5.5, -1.9], radius: 0.08, height: 3.0}
  - {type: coat_rack, at: [6.0, 2.2], coats: [navy, dark_red, khaki]}
  - {type: box, at: [3.6, -2.0], yaw: 25, size: [0.6, 0.45, 0.5]}
people:
  - id: 1
    height: 1.80
    shirt: red
    trousers: denim
    hair: hair_black
    speed: 1.2
    path: [[4.0, 2.2], [4.0, -2.2]]
  - id: 2
    height: 1.65
    build: 0.9
    shirt: carpet
    trousers: black
    hair: hair_blond
    skin: skin_light
    path: [[5.5, 0.3]]
    facing: 180
  - id: 3
    height: 1.72
    build: 1.15
    shirt: green
    trousers: khaki
    sleeves: short
    speed: 0.9
    path: [[7.5, -1.0], [6.2, 0.8]]
