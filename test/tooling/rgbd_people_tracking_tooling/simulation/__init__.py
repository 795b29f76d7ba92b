"""The person follower's closed-loop test bed (ROS-free unless named *_node):
  diff_drive         DiffDriveSimulator: the simulated base of the closed-loop tests
  diff_drive_node    rospy node diff_drive_sim: cmd_vel in, odom and tf out
  scripted_people    scripted walkers, an idealised tracker, built-in scenes
  scripted_scene_node  rospy node: a scripted scene with a simulated clock, for tests
  kinematic_loop     follower + base + idealised tracker in one loop, no ROS
  closed_loop_record, follow_metrics   the closed-loop recording, pass criteria and top-view plot
"""
