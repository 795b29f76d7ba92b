"""rgbd_people_tracking: Python side (test harness, person follower). ROS-free logic lives here."""
