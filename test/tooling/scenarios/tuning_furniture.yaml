# Tuning scene of the track evidence rule (tracker.h): its score distributions set the bounds, so it
# is never scored. Cabinets, boxes and a coat rack in another layout, two people passing them.
description: Tuning only - cabinets, boxes and a coat rack, two people passing (300 frames)
seed: 101
frames: 300
rate: 30.0
depth_resolution: qvga
room: {x: [-2.0, 12.0], y: [-4.0, 4.0], height: 3.0}
robot:
  pose: [0.0, 0.0, 0.0]
sensors:
  - {name: camera, mount: [0.1, 0.0, 1.15], tilt: 5.0}
obstacles:
  - {type: cabinet, at: [4.5, -1.0], yaw: 60, size: [0.8, 0.45, 1.8], color: [140, 140, 150]}
  - {type: cabinet, at: [7.0, 1.8], size: [0.45, 1.4, 1.9], color: wood}
  - {type: coat_rack, at: [5.5, 1.5], coats: [dark_grey, teal, brown]}
  - {type: box, at: [3.5, 1.5], size: [0.7, 0.5, 0.9], color: cardboard}
  - {type: box, at: [8.0, -1.8], yaw: 45, size: [0.5, 0.4, 1.3]}
  - {type: pole, at: [6.0, -2.5], radius: 0.15, height: 3.0}
people:
  - id: 1
    height: 1.74
    shirt: purple
    trousers: black
    speed: 1.0
    path: [[3.0, -2.5], [5.2, -0.4], [8.0, 0.8]]
  - id: 2
    height: 1.80
    shirt: yellow
    trousers: denim
    speed: 0.7
    start_time: 2.0
    path: [[7.6, 3.2], [7.6, 0.0], [5.0, 0.5]]
