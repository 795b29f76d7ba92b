<!-- One sensor's detection module (paper Fig. 3): ground initialization, voxel filter and people
     detector, in the sensor's namespace. With use_nodelets they load into `manager` (zero-copy)
     through nodelet_loader, which loads them again whenever the manager is respawned; otherwise each
     runs as its own process (`nodelet standalone`), with the same parameters. With respawn, every
     process comes back after respawn_delay when it dies, and ground_initialization stays up
     (keep_alive: re-publishes its plane, ~reestimate / ~republish services). -->
<launch>
  <arg name="camera" default="camera" doc="sensor namespace: topics &lt;camera&gt;/depth_registered/points, &lt;camera&gt;/rgb/image_color, &lt;camera&gt;/rgb/camera_info"/>
  <arg name="manager" default="rgbd_people_tracking_manager" doc="name of the nodelet manager (global; one per host)"/>
  <arg name="use_nodelets" default="true" doc="true: voxel filter, detector and tracker in one nodelet manager (zero copy); false: each in its own process"/>
  <arg name="fixed_frame" default="odom" doc="frame the detections and tracks are expressed in (z up, z = 0 on the floor)"/>
  <arg name="base_frame" default="base_link" doc="robot base frame whose z = 0 plane is the floor (ground:=tf)"/>
  <!-- ground: tf (floor of base_frame; needs no person, follows a moving robot), estimate (RANSAC
       on the first cloud), click (three floor points in the image), file (ground_file), auto -->
  <arg name="ground" default="tf" doc="where the floor comes from: tf (base_frame z = 0), estimate (RANSAC on a cloud), click (three points), file (ground_file), auto"/>
  <arg name="ground_file" default="" doc="yaml ground plane to load (ground:=file)"/>
  <arg name="ground_output_file" default="" doc="yaml file to save the ground plane to"/>
  <arg name="sensor_height" default="-1" doc="ground:=estimate: the sensor's height over the floor (m); planes more than 0.5 m off are refused; -1: from tf, else unknown"/>
  <arg name="up_axis" default="" doc="ground:=estimate: the sensor's up axis in its optical frame (-y landscape, x or -x portrait); given with sensor_height, a level mount whose prior plane is used when no floor is in view; empty: -y, and no such prior"/>
  <arg name="portrait" default="false" doc="sensor mounted vertically (images turned upright)"/>
  <arg name="svm_file" default="" doc="PCL-format HOG SVM (yaml) instead of OpenCV's default people detector"/>
  <arg name="confidence_threshold" default="" doc="HOG score a cluster needs to be a detection; empty: config/people_detector.yaml's"/>
  <!-- depth_images: the sensor's registered depth image (+ camera_info, RGB image) instead of its
       cloud; the voxels come straight from the images (rgbd_people_tracking/depth_image_voxel_filter),
       or, with voxel_filter:=pcl/VoxelGrid, from depth_image_proc's cloud -->
  <arg name="depth_images" default="false" doc="true: voxels straight from depth_registered/image_raw + camera_info + rgb/image_color (no XYZRGB cloud)"/>
  <arg name="voxel_filter" default="rgbd_people_tracking/voxel_filter" doc="voxel filter nodelet: rgbd_people_tracking/voxel_filter or pcl/VoxelGrid"/>
  <!-- the camera's topic names in its namespace (tracking.launch's driver:= presets set them) -->
  <arg name="rgb_image" default="rgb/image_color" doc="RGB image topic in the camera namespace"/>
  <arg name="rgb_info" default="rgb/camera_info" doc="its camera_info"/>
  <arg name="depth_image" default="depth_registered/image_raw" doc="depth image registered to the RGB image (depth_images:=true)"/>
  <arg name="depth_info" default="depth_registered/camera_info" doc="its camera_info"/>
  <arg name="cloud" default="depth_registered/points" doc="XYZRGB cloud (depth_images:=false)"/>
  <arg name="fixed_camera" default="false" doc="true: a camera that does not move (tripod, wall): ground_initialization publishes a static tf fixed_frame -> camera from the floor it finds"/>
  <arg name="kinect_driver" default="false" doc="true: load the built-in Kinect v1 driver (rgbd_people_tracking/kinect_driver, libfreenect) into the manager, publishing the camera's topics"/>
  <arg name="respawn" default="false" doc="a stage (or the manager) that dies is started again; nodelets are loaded again"/>
  <arg name="respawn_delay" default="0.5" doc="s before a dead process is started again"/>
  <arg name="output" default="log" doc="log or screen: where the nodes print"/>

  <!-- nodelets: `rosrun rgbd_people_tracking nodelet_loader TYPE /MANAGER`; nodes: `rosrun nodelet nodelet standalone TYPE` -->
  <arg name="loader_pkg" value="$(eval 'rgbd_people_tracking' if use_nodelets else 'nodelet')"/>
  <arg name="loader_type" value="$(eval 'nodelet_loader' if use_nodelets else 'nodelet')"/>
  <arg name="nodelet_mode" value="$(eval ('' if use_nodelets else 'standalone '))" doc="internal: nodelet's 'standalone' in nodes mode (not to be set)"/>
  <arg name="nodelet_manager" value="$(eval ('/' + manager) if use_nodelets else '')"/>
  <arg name="voxel_plugin" value="$(eval 'rgbd_people_tracking/depth_image_voxel_filter' if depth_images and voxel_filter == 'rgbd_people_tracking/voxel_filter' else voxel_filter)"/>

  <group ns="$(arg camera)">
    <remap from="rgb/image_color" to="$(arg rgb_image)"/>
    <remap from="rgb/camera_info" to="$(arg rgb_info)"/>
    <remap from="depth_registered/image_raw" to="$(arg depth_image)"/>
    <remap from="depth_registered/camera_info" to="$(arg depth_info)"/>

    <node if="$(arg kinect_driver)" pkg="$(arg loader_pkg)" type="$(arg loader_type)" name="kinect_driver" output="$(arg output)"
          args="$(arg nodelet_mode) rgbd_people_tracking/kinect_driver $(arg nodelet_manager)" respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)">
      <param name="frame_id" value="$(arg camera)_rgb_optical_frame"/>
    </node>

    <!-- depth_image_proc: organized XYZRGB cloud from the registered depth image and the RGB image,
         for pcl/VoxelGrid and ground_initialization; lazy, so idle when nothing reads the cloud -->
    <node if="$(arg depth_images)" pkg="$(arg loader_pkg)" type="$(arg loader_type)" name="points_xyzrgb" output="$(arg output)"
          args="$(arg nodelet_mode) depth_image_proc/point_cloud_xyzrgb $(arg nodelet_manager)" respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)">
      <remap from="rgb/image_rect_color" to="$(arg rgb_image)"/>
      <remap from="depth_registered/image_rect" to="$(arg depth_image)"/>
    </node>

    <node unless="$(eval ground == 'tf')" pkg="rgbd_people_tracking" type="ground_initialization"
          name="ground_initialization" output="$(arg output)" respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)">
      <param name="mode" value="$(arg ground)"/>
      <param name="input_file" value="$(arg ground_file)"/>
      <param name="output_file" value="$(arg ground_output_file)"/>
      <param name="sensor_height" value="$(arg sensor_height)"/>
      <param if="$(eval up_axis != '')" name="up_axis" value="$(arg up_axis)"/>
      <param name="base_frame" value="$(arg base_frame)"/>
      <param name="keep_alive" value="$(arg respawn)"/>
      <param name="fixed_frame" value="$(arg fixed_frame)"/>
      <param if="$(arg fixed_camera)" name="floor_frame" value="$(arg fixed_frame)"/>
      <remap unless="$(arg depth_images)" from="depth_registered/points" to="$(arg cloud)"/>
    </node>

    <node pkg="$(arg loader_pkg)" type="$(arg loader_type)" name="voxel_grid" output="$(arg output)" respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)"
          args="$(arg nodelet_mode) $(arg voxel_plugin) $(arg nodelet_manager)">
      <rosparam file="$(find rgbd_people_tracking)/config/voxel_filter.yaml" command="load"/>
      <!-- pcl/VoxelGrid's own names for the same settings (test_stage_params.py checks they are voxel_filter.yaml's) -->
      <param name="leaf_size" value="0.06"/>
      <param name="filter_field_name" value="z"/>
      <param name="filter_limit_min" value="0.5"/>
      <param name="filter_limit_max" value="9.0"/>
      <remap from="~input" to="$(arg cloud)"/>
    </node>

    <node pkg="$(arg loader_pkg)" type="$(arg loader_type)" name="people_detector" output="$(arg output)" respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)"
          args="$(arg nodelet_mode) rgbd_people_tracking/people_detector $(arg nodelet_manager)">
      <rosparam file="$(find rgbd_people_tracking)/config/people_detector.yaml" command="load"/>
      <param name="fixed_frame" value="$(arg fixed_frame)"/>
      <param name="base_frame" value="$(arg base_frame)"/>
      <param name="ground_source" value="$(eval 'tf' if ground == 'tf' else 'topic')"/>
      <param name="portrait" value="$(arg portrait)"/>
      <param name="svm_file" value="$(arg svm_file)"/>
      <param if="$(eval confidence_threshold != '')" name="confidence_threshold" value="$(arg confidence_threshold)"/>
      <remap from="detections" to="/detector/output"/>
    </node>
  </group>
</launch>
