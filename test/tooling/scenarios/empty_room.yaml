# Evaluation scene (not tuned on): a furnished room with nobody in it, 10 s from a static robot.
# Cabinets seen from the front and from the side, a tall narrow cabinet (a shelf's silhouette),
# boxes, coats on two racks, a table with a chair, a whiteboard and a pole: every track is false.
description: No people - furniture, clutter and coats on racks (300 frames); every track is false
seed: 21
frames: 300
rate: 30.0
depth_resolution: qvga
room: {x: [-2.0, 12.0], y: [-4.0, 4.0], height: 3.0}
robot:
  pose: [0.0, 0.0, 0.0]
sensors:
  - {name: camera, mount: [0.1, 0.0, 1.15], tilt: 5.0}
obstacles:
  - {type: cabinet, at: [4.0, 1.6], size: [0.45, 0.8, 1.8]}
  - {type: cabinet, at: [6.5, -1.5], yaw: 90, size: [0.5, 1.0, 1.9], color: wood}
  - {type: cabinet, at: [8.0, 2.4], yaw: 35, size: [0.4, 0.9, 2.0], color: [120, 125, 135]}
  - {type: coat_rack, at: [5.0, -0.3], coats: [navy, dark_red, khaki, dark_grey]}
  - {type: coat_rack, at: [9.0, 0.2], coats: [black, beige, denim]}
  - {type: box, at: [3.0, -1.2], yaw: 20, size: [0.6, 0.5, 0.6]}
  - {type: box, at: [7.5, 0.9], size: [0.5, 0.5, 1.2], color: cardboard}
  - {type: table, at: [8.5, -1.2], size: [1.4, 0.8, 0.75]}
  - {type: chair, at: [8.4, -0.3], yaw: -90}
  - {type: pole, at: [10.0, 2.0], radius: 0.12, height: 3.0}
  - {type: whiteboard, at: [10.5, -2.5], yaw: 0, size: [1.8, 1.2]}
people: []
