# The ablation's crossing case: two people walk towards each other behind a cabinet, meet there
# and both turn back. While hidden, a constant-velocity track carries each one on to where the
# other comes out; only their clothes tell them apart (the appearance term).
description: Static robot, two people meet behind a cabinet and turn back (appearance ablation)
seed: 21
frames: 270
rate: 30.0
depth_resolution: qvga
room: {x: [-1.5, 10.0], y: [-4.5, 4.5], height: 3.0}
robot:
  pose: [0.0, 0.0, 0.0]
sensors:
  - {name: camera, mount: [0.1, 0.0, 1.15], tilt: 5.0}
obstacles:
  - {type: cabinet, at: [3.8, 0.0], yaw: 180, size: [0.5, 1.4, 1.95], color: [130, 135, 145]}
people:
  - id: 1
    height: 1.78
    shirt: blue
    trousers: denim
    hair: hair_black
    speed: 1.0
    path: [[5.3, 3.2], {at: [5.3, 0.15], wait: 0.3}, [5.3, 2.3]]
  - id: 2
    height: 1.70
    build: 0.95
    shirt: orange
    trousers: black
    hair: hair_brown
    skin: skin_medium
    speed: 1.0
    path: [[5.9, -3.2], {at: [5.9, -0.15], wait: 0.3}, [5.9, -2.3]]
