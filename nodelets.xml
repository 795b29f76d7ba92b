<class_libraries>
<library path="lib/librgbd_people_tracking_nodelets">
  <class name="rgbd_people_tracking/voxel_filter"
         type="rgbd_people_tracking::VoxelFilterNodelet" base_class_type="nodelet::Nodelet">
    <description>Voxel grid with a depth range; exploits organized clouds.</description>
  </class>
  <class name="rgbd_people_tracking/depth_image_voxel_filter"
         type="rgbd_people_tracking::DepthImageVoxelFilterNodelet" base_class_type="nodelet::Nodelet">
    <description>The same voxels straight from a registered depth image, its camera_info and the RGB image.</description>
  </class>
  <class name="rgbd_people_tracking/people_detector"
         type="rgbd_people_tracking::PeopleDetectorNodelet" base_class_type="nodelet::Nodelet">
    <description>Ground removal, clustering, head-based sub-clustering and HOG validation.</description>
  </class>
  <class name="rgbd_people_tracking/tracker"
         type="rgbd_people_tracking::TrackerNodelet" base_class_type="nodelet::Nodelet">
    <description>UKF + online AdaBoost multi-person tracker fusing every sensor's detections.</description>
  </class>
</library>
<library path="lib/librgbd_people_tracking_kinect_nodelet">
  <class name="rgbd_people_tracking/kinect_driver"
         type="rgbd_people_tracking::KinectDriverNodelet" base_class_type="nodelet::Nodelet">
    <description>Kinect v1 through libfreenect: RGB, registered depth (mm) and camera_info on the detection module's topics.</description>
  </class>
</library>
</class_libraries>
