<!-- Several sensors, one tracker (paper section 4.2): one detection module per sensor namespace,
     all publishing to /detector/output, and one tracker fusing them as they arrive. Extrinsics come
     from tf only (a bag's /tf_static, or the robot's description), so no sensor needs other setup.

     One host, three sensors (the built-in scenario three_sensors):
       roslaunch rgbd_people_tracking multi_sensor.launch bag:=/path/three_sensors.bag
     Other sensors (at most three namespaces; roslaunch has no loops): cameras:="front left"

     Several hosts (one ROS master; on every host unset ROS_HOSTNAME, set ROS_IP to the host's own
     address and ROS_MASTER_URI to the master's). Manager names are global: give each host its own.
       master host:  roscore &
                     roslaunch rgbd_people_tracking multi_sensor.launch detection:=false use_sim_time:=true
                     (the tracker only; add bag:=... to play a recording from here)
       sensor host:  roslaunch rgbd_people_tracking multi_sensor.launch tracker:=false cameras:=cam1 \
                               manager:=cam1_manager use_sim_time:=true
     test/python/test_multi_host.py runs exactly this over network namespaces. -->
<launch>
  <arg name="cameras" default="cam1 cam2 cam3" doc="sensor namespaces, space separated, at most three"/>
  <arg name="detection" default="true" doc="false on a host that only runs the tracker"/>
  <arg name="tracker" default="true" doc="false on a host that only runs detection modules"/>
  <arg name="image_camera" default="$(eval (cameras.split() + [''])[len(cameras.split()) // 2])" doc="the sensor whose RGB image /tracker/image draws on (default: the middle one)"/>
  <arg name="bag" default="" doc="play this bag (with its clock) instead of live topics; empty: live sensor topics"/>
  <arg name="bag_rate" default="1.0" doc="rosbag play --rate"/>
  <arg name="bag_delay" default="3.0" doc="s before playing the bag, so that the graph is up"/>
  <arg name="use_sim_time" default="$(eval bag != '')" doc="true when a bag (played here or elsewhere) gives /clock; default: true when bag is set"/>
  <arg name="use_nodelets" default="true" doc="true: voxel filter, detector and tracker in one nodelet manager (zero copy); false: each in its own process"/>
  <arg name="manager" default="rgbd_people_tracking_manager" doc="name of the nodelet manager (global; one per host)"/>
  <arg name="start_manager" default="true" doc="false: load into a manager (named manager) started elsewhere, e.g. a camera driver's, for zero copy from the driver"/>
  <arg name="num_worker_threads" default="4" doc="worker threads of the nodelet manager"/>
  <arg name="fixed_frame" default="odom" doc="frame the detections and tracks are expressed in (z up, z = 0 on the floor)"/>
  <arg name="base_frame" default="base_link" doc="robot base frame whose z = 0 plane is the floor (ground:=tf)"/>
  <arg name="ground" default="tf" doc="where the floor comes from: tf (base_frame z = 0), estimate (RANSAC on a cloud), click (three points), file (ground_file), auto"/>
  <arg name="portrait" default="false" doc="sensor mounted vertically (images turned upright)"/>
  <arg name="svm_file" default="" doc="PCL-format HOG SVM (yaml) instead of OpenCV's default people detector"/>
  <arg name="confidence_threshold" default="" doc="HOG score a cluster needs to be a detection; empty: config/people_detector.yaml's"/>
  <arg name="depth_images" default="false" doc="true: voxels straight from depth_registered/image_raw + camera_info + rgb/image_color (no XYZRGB cloud)"/>
  <arg name="voxel_filter" default="rgbd_people_tracking/voxel_filter" doc="voxel filter nodelet: rgbd_people_tracking/voxel_filter or pcl/VoxelGrid"/>
  <arg name="respawn" default="true" doc="a stage (or the manager) that dies is started again; nodelets are loaded again"/>
  <arg name="respawn_delay" default="1.0" doc="s before a dead process is started again"/>
  <arg name="output" default="log" doc="log or screen: where the nodes print"/>

  <arg name="camera1" value="$(eval (cameras.split() + ['', '', ''])[0] if detection else '')"/>
  <arg name="camera2" value="$(eval (cameras.split() + ['', '', ''])[1] if detection else '')"/>
  <arg name="camera3" value="$(eval (cameras.split() + ['', '', ''])[2] if detection else '')"/>
  <arg name="modules" value="$(eval camera1 != '')"/>
  <!-- roslaunch has no error tag: a missing file whose name says what is wrong stops the launch -->
  <include if="$(eval len(cameras.split()) > 3)" file="multi_sensor.launch: at most three cameras, got $(arg cameras)"/>

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>
  <node if="$(eval bag != '')" pkg="rosbag" type="play" name="player" output="$(arg output)" required="true"
        args="--clock --quiet --delay=$(arg bag_delay) --rate=$(arg bag_rate) $(arg bag)"/>

  <node if="$(eval use_nodelets and start_manager and (modules or tracker))" pkg="nodelet" type="nodelet" name="$(arg manager)"
        args="manager" output="$(arg output)" respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)">
    <param name="num_worker_threads" value="$(arg num_worker_threads)"/>
  </node>

  <include if="$(eval camera1 != '')" file="$(find rgbd_people_tracking)/launch/detection_module.launch">
    <arg name="camera" value="$(arg camera1)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="use_nodelets" value="$(arg use_nodelets)"/>
    <arg name="fixed_frame" value="$(arg fixed_frame)"/>
    <arg name="base_frame" value="$(arg base_frame)"/>
    <arg name="ground" value="$(arg ground)"/>
    <arg name="portrait" value="$(arg portrait)"/>
    <arg name="svm_file" value="$(arg svm_file)"/>
    <arg name="confidence_threshold" value="$(arg confidence_threshold)"/>
    <arg name="depth_images" value="$(arg depth_images)"/>
    <arg name="voxel_filter" value="$(arg voxel_filter)"/>
    <arg name="respawn" value="$(arg respawn)"/>
    <arg name="respawn_delay" value="$(arg respawn_delay)"/>
    <arg name="output" value="$(arg output)"/>
  </include>

  <include if="$(eval camera2 != '')" file="$(find rgbd_people_tracking)/launch/detection_module.launch">
    <arg name="camera" value="$(arg camera2)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="use_nodelets" value="$(arg use_nodelets)"/>
    <arg name="fixed_frame" value="$(arg fixed_frame)"/>
    <arg name="base_frame" value="$(arg base_frame)"/>
    <arg name="ground" value="$(arg ground)"/>
    <arg name="portrait" value="$(arg portrait)"/>
    <arg name="svm_file" value="$(arg svm_file)"/>
    <arg name="confidence_threshold" value="$(arg confidence_threshold)"/>
    <arg name="depth_images" value="$(arg depth_images)"/>
    <arg name="voxel_filter" value="$(arg voxel_filter)"/>
    <arg name="respawn" value="$(arg respawn)"/>
    <arg name="respawn_delay" value="$(arg respawn_delay)"/>
    <arg name="output" value="$(arg output)"/>
  </include>

  <include if="$(eval camera3 != '')" file="$(find rgbd_people_tracking)/launch/detection_module.launch">
    <arg name="camera" value="$(arg camera3)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="use_nodelets" value="$(arg use_nodelets)"/>
    <arg name="fixed_frame" value="$(arg fixed_frame)"/>
    <arg name="base_frame" value="$(arg base_frame)"/>
    <arg name="ground" value="$(arg ground)"/>
    <arg name="portrait" value="$(arg portrait)"/>
    <arg name="svm_file" value="$(arg svm_file)"/>
    <arg name="confidence_threshold" value="$(arg confidence_threshold)"/>
    <arg name="depth_images" value="$(arg depth_images)"/>
    <arg name="voxel_filter" value="$(arg voxel_filter)"/>
    <arg name="respawn" value="$(arg respawn)"/>
    <arg name="respawn_delay" value="$(arg respawn_delay)"/>
    <arg name="output" value="$(arg output)"/>
  </include>

  <include if="$(arg tracker)" file="$(find rgbd_people_tracking)/launch/tracker.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="use_nodelets" value="$(arg use_nodelets)"/>
    <arg name="fixed_frame" value="$(arg fixed_frame)"/>
    <arg name="image_topic" value="$(eval '/' + image_camera + '/rgb/image_color' if image_camera != '' else '')"/>
    <arg name="respawn" value="$(arg respawn)"/>
    <arg name="respawn_delay" value="$(arg respawn_delay)"/>
    <arg name="output" value="$(arg output)"/>
  </include>
</launch>
