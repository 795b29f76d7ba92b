# The ablation's side-by-side case: two people walk side by side, one a step ahead, and swap
# lanes while a cabinet hides them. Each comes out where the track of the other was heading;
# only their clothes tell them apart (the appearance term).
description: Static robot, two people side by side swap lanes behind a cabinet (appearance ablation)
seed: 22
frames: 240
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
    height: 1.80
    shirt: green
    trousers: khaki
    hair: hair_blond
    speed: 1.0
    path: [[5.3, -3.2], [5.3, -0.4], [5.9, 0.4], [5.9, 3.2]]
  - id: 2
    height: 1.68
    build: 0.9
    shirt: dark_red
    trousers: navy
    hair: hair_black
    skin: skin_dark
    speed: 1.0
    path: [[5.9, -2.5], [5.9, -0.1], [5.3, 0.6], [5.3, 3.9]]
