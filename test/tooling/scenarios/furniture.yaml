# Evaluation scene (not tuned on): three people walk past and behind cabinets (one tall and narrow,
# like a shelf seen from the side) and a coat rack, from a static robot, 10 s. A track that
# follows a person past furniture must not stay on it, and nobody's id may switch.
description: People walking past and behind cabinets and a coat rack (300 frames)
seed: 31
frames: 300
rate: 30.0
depth_resolution: qvga
room: {x: [-2.0, 12.0], y: [-4.0, 4.0], height: 3.0}
robot:
  pose: [0.0, 0.0, 0.0]
sensors:
  - {name: camera, mount: [0.1, 0.0, 1.15], tilt: 5.0}
obstacles:
  - {type: cabinet, at: [5.0, 1.2], size: [0.6, 1.2, 1.9]}
  - {type: cabinet, at: [6.5, -1.4], yaw: 30, size: [0.8, 0.45, 1.8], color: wood}
  - {type: cabinet, at: [3.8, -1.8], size: [1.0, 0.4, 2.0], color: [120, 125, 135]}
  - {type: coat_rack, at: [7.5, 0.6], coats: [navy, dark_red, khaki]}
  - {type: box, at: [9.4, -1.0], size: [0.5, 0.5, 0.7]}
people:
  - id: 1
    height: 1.78
    shirt: blue
    trousers: denim
    hair: hair_black
    speed: 1.0
    path: [[3.0, 0.3], [8.5, 0.0], [8.5, -2.5]]
  - id: 2
    height: 1.68
    build: 0.9
    shirt: orange
    trousers: black
    hair: hair_brown
    speed: 0.8
    start_time: 1.0
    path: [[6.0, 3.0], [6.0, 0.3], [4.4, 0.0]]
  - id: 3
    height: 1.84
    build: 1.1
    shirt: green
    trousers: khaki
    skin: skin_dark
    speed: 0.9
    start_time: 0.5
    path: [[4.6, -3.5], [4.6, -1.2], [3.0, -1.0]]
