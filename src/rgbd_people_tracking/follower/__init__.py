"""Person follower: drives a robot after one tracked person (paper section 4.1.1).

ROS-free (import without rospy or a master):
  person_follower    PersonFollower: tracks + robot pose in, velocity command + status out
  control_law        distance / bearing errors to velocities, speed, braking and acceleration limits
  target_selection   follow an id, or the nearest person in front and lock on; changeable at run time
  stop_conditions    StopReason and the checks behind it
  params             FollowerParams: every node parameter with its default (config/follower.yaml)
  tracks, geometry   the tracker's output and planar frames, without message types
  diff_drive         DiffDriveSimulator: the simulated base of the closed-loop tests
  scripted_people    scripted walkers, an idealised tracker, built-in scenes
  kinematic_loop     follower + base + idealised tracker in one loop, no ROS
  follow_metrics     the closed-loop pass criteria and the top-view plot
rospy nodes (the only modules importing rospy): node (person_follower), diff_drive_node
(diff_drive_sim), scripted_scene_node (scripted scene with simulated clock, for tests).
"""
