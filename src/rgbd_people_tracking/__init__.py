"""rgbd_people_tracking: the Python side of the product, the person follower (follower/) and the
--help of its rospy nodes (node_help). The test and measurement tooling is the separate package
rgbd_people_tracking_tooling (test/tooling), not installed with the product."""
