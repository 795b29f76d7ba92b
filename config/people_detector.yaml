# people_detector nodelet (rgbd_people_tracking/people_detector): ~parameters with their defaults.
# Marked (live) ones are also in dynamic_reconfigure. The table in src/ros/parameters.cpp
# (docs/parameters.md) is the reference: test/python/test_stage_params.py checks this file against it.
fixed_frame: odom            # detections are published in this frame (tf at the cloud's stamp)
base_frame: base_link        # z = 0 on the floor; used when ground_source is tf
ground_source: topic         # topic: ground_initialization/output; tf: floor of base_frame; parameter: ground_plane
# ground_plane: [a, b, c, d] # with ground_source: parameter, the plane in the sensor frame
sensor_height_range: [0.2, 3.0]  # m: a ground plane putting the sensor outside this is refused
ground_tf_max_angle_deg: 20.0    # ... and one this far from base_frame's floor in tf (when tf has it); also the
                                 # most fixed_frame's z may be from the floor's up (else no detections)
ground_tf_max_height_difference: 0.5  # m
max_points: 1400000          # larger voxel clouds are refused
max_image_pixels: 10000000   # larger images and camera_info sizes are refused
max_image_delay: 0.02        # s: how far the RGB image's stamp may be from the cloud's
voxel_filter: voxel_grid     # the voxel size is this voxel filter's voxel_size (pcl/VoxelGrid: leaf_size),
                             # followed when it is reconfigured; the detector has none of its own
ground_threshold: 0.12       # points within this of the floor are removed (m): two voxels, as PCL
refine_ground: true          # refit the plane to each frame's floor points (as PCL does) ...
max_ground_change_deg: 10.0  # ... refusing a refit farther than this from the given plane
max_ground_change_m: 0.2
cluster_tolerance: 0.12      # (live) Euclidean clustering tolerance (m), about twice the voxel size
min_cluster_points: 30       # at 0.06 m voxels
min_fragment_points: 8       # smaller clusters from this size still join the merge of clusters close on the floor (a far person's pieces a depth step apart); the merged one needs min_cluster_points
max_cluster_points: 5000
min_height: 1.3              # (live) shortest person (m)
max_height: 2.3              # (live) tallest person (m)
min_width: 0.1               # (live) narrowest person cluster (m)
max_width: 8.0               # (live) widest person cluster before sub-clustering (m)
heads_minimum_distance: 0.3  # (live) closest two heads may be (m)
# confidence_threshold:       # (live) HOG score a person needs; default -1.0 with OpenCV's classifier,
                             # -1.5 with svm_file (the two score on different scales)
portrait: false              # sensor mounted vertically (image rotated 90 degrees)
svm_file: ""                 # a PCL-format linear SVM yaml instead of OpenCV's default people detector
                             # (e.g. PCL's trainedLinearSVMForPeopleDetectionWithHOG.yaml, threshold -1.5)
histogram_bins_per_channel: 4  # colour histogram sent to the tracker: 4^3 = 64 floats per person
max_feet_height: 0.35        # fully_visible needs a point of the person this close to the floor (m)
reject_floating: true        # drop clusters with no legs while the floor in front of them is in view and
                             # nothing nearer hides where their legs would be (coats on a rack, not a person)
occlusion_aware_hog: true    # a candidate whose lower part something nearer hides (a cabinet, a table)
                             # is scored on the HOG blocks that show it
border_aware_hog: true       # a candidate whose HOG window the image's left or right border cuts is also
                             # scored on the blocks inside the image (those outside as neutral), and the
                             # better score counts
side_occlusion_aware_hog: true  # a candidate that something nearer hides at its left or right side (a person
                             # half behind another) is also scored on the blocks that show it (the
                             # occluder's as neutral), and the better score counts
detect_truncated: true       # clusters cut by the image's top border (people closer than ~2 m, head out
                             # of view) become truncated detections when their trunk's shape says person
