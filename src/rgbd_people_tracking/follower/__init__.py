"""Person-follower logic: target selection, control law, stop conditions (no rospy)."""
