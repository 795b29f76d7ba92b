"""Person follower: drives a robot after one tracked person (paper section 4.1.1).

ROS-free (import without rospy or a master):
  person_follower    PersonFollower: tracks + robot pose in, velocity command + status out
  control_law        distance / bearing errors to velocities, speed, braking and acceleration limits
  target_selection   follow an id, or the nearest person in front and lock on; changeable at run time
  stop_conditions    StopReason and the checks behind it
  params             FollowerParams: every node parameter with its default (config/follower.yaml)
  tracks, geometry   the tracker's output and planar frames, without message types
rospy node (the only module importing rospy): node (person_follower).
The simulated base and scripted people of the closed-loop tests are in
rgbd_people_tracking_tooling.simulation.
"""
