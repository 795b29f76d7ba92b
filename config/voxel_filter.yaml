# voxel_filter nodelet (rgbd_people_tracking/voxel_filter, depth_image_voxel_filter): ~parameters with
# their defaults (the table in src/ros/parameters.cpp; docs/parameters.md). Marked (live) ones are also
# in dynamic_reconfigure.
# One voxel size for the detection module: the people detector has no voxel_size of its own; it
# follows this one (its `voxel_filter` parameter names this nodelet), also when it is reconfigured.
voxel_size: 0.06     # (live) voxel edge (m); the detector's ground refit and height-map bins follow it
min_depth: 0.5       # (live) points nearer than this along the optical axis are dropped (m)
max_depth: 9.0       # (live) points farther than this are dropped (m); Kinect v1 depth is poor past ~8 m
max_points: 1400000  # larger input clouds are refused with a message (1280x1024 fits)
