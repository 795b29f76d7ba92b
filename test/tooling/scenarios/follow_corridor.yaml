# The person follower's closed-loop scenario (issue 6, paper section 4.1.1): rendered frame by frame by
# the synthetic sensor from wherever the follower has driven the robot (robot.pose is only its start).
# Person 1 (the target) waits 1.1 m in front of the robot, walks down the corridor, turns left into the
# side hall and vanishes in mid-view at 15.3 s. Person 2, dressed like the carpet, walks beside it on
# its right, half a step ahead so that it stays in view, and goes on straight when it turns; person 3
# crosses between the target and the robot (from its left, 0.5 m behind it, at 4.7 s);
# person 4 comes the other way on the left.
#
# The sensor is where a user mounts it: at the front of the base, 1.1 m high, looking straight ahead
# (Kinect v1 field of view). At the closed-loop test's follow distance (1.2 m from base_link, about
# 1 m from the camera) it sees the target from the shoulders to the thighs only: the detector's
# truncated-person check.
description: Follower closed loop - target walks a corridor and turns, companion, crossing, oncoming, vanish
seed: 61
frames: 262
rate: 15.0
depth_resolution: qvga
room: {x: [-3.0, 12.5], y: [-2.5, 6.5], height: 3.0}
robot:
  pose: [0.0, 0.0, 0.0]
sensors:
  - {name: camera, mount: [0.2, 0.0, 1.1], tilt: 0.0}
obstacles:
  - {type: pole, at: [5.0, -2.2], radius: 0.08, height: 3.0}
  - {type: box, at: [7.0, 2.6], yaw: 15, size: [0.6, 0.45, 0.5]}
  - {type: cabinet, at: [11.9, -1.5], yaw: 90, size: [0.8, 0.45, 1.8]}
people:
  - id: 1                      # the target
    height: 1.78
    shirt: red
    trousers: denim
    hair: hair_black
    speed: 0.9
    vanish: true
    path: [{at: [1.1, 0.0], wait: 1.5}, [9.0, 0.0], [9.0, 4.5]]
  - id: 2                      # beside the target, dressed like the carpet
    height: 1.70
    build: 1.1
    shirt: carpet
    trousers: carpet
    hair: hair_brown
    skin: skin_light
    speed: 0.9
    path: [{at: [1.7, -0.65], wait: 1.5}, [11.0, -0.65]]
  - id: 3                      # crosses between the target and the robot
    height: 1.72
    shirt: green
    trousers: khaki
    sleeves: short
    speed: 1.3
    start_time: 2.0
    vanish: true
    path: [[3.5, 3.5], [3.5, -2.3]]
  - id: 4                      # comes the other way, on the target's left
    height: 1.84
    build: 1.2
    shirt: purple
    trousers: dark_grey
    hair: hair_blond
    speed: 1.0
    start_time: 2.0
    vanish: true
    path: [[11.5, 1.5], [-2.0, 1.5]]
