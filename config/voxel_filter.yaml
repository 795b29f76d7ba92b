# voxel_filter nodelet (rgbd_people_tracking/voxel_filter): ~parameters with their defaults.
# Live-tunable with dynamic_reconfigure.
voxel_size: 0.06     # voxel edge (m); the detector's clustering defaults follow it
min_depth: 0.5       # points nearer than this along the optical axis are dropped (m)
max_depth: 9.0       # points farther than this are dropped (m); Kinect v1 depth is poor past ~8 m
max_points: 1400000  # larger input clouds are refused with a message (1280x1024 fits)
