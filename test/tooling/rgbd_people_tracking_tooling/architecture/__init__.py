"""The ROS architecture as something to run and measure (paper sections 3 and 4.2): ROS graphs
started and stopped from Python (one host or several network-namespace hosts), their recorded
output analysed, and the architecture benchmark (Tables 1, 2 and 5). Nothing here imports rospy
at module level; the ROS graph runs in child processes."""
