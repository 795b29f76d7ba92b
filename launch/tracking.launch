<!-- The whole pipeline for one sensor: (bag player), detection module, tracker, (rviz), (follower).
     roslaunch rgbd_people_tracking tracking.launch bag:=/path/scenario.bag
     roslaunch rgbd_people_tracking tracking.launch camera:=camera ground:=estimate   (live sensor) -->
<launch>
  <arg name="camera" default="camera" doc="sensor namespace: topics &lt;camera&gt;/depth_registered/points, &lt;camera&gt;/rgb/image_color, &lt;camera&gt;/rgb/camera_info"/>
  <arg name="sensor" default="" doc="kinect: start the built-in Kinect v1 driver (libfreenect; rgbd_people_tracking/kinect_driver) in the manager, on &lt;camera&gt;'s topics; empty: the topics come from a bag or a driver started elsewhere"/>
  <arg name="driver" default="" doc="topic names of a camera driver started elsewhere: openni2 or freenect (openni2_launch / freenect_launch with depth_registration:=true), realsense2 (realsense2_camera rs_camera.launch align_depth:=true); empty: this package's names (a bag, sensor:=kinect)"/>
  <!-- each preset's topics in the camera namespace: RGB image, its camera_info, registered depth image, its camera_info, cloud -->
  <arg name="driver_topics" value="$(eval ' '.join({'': ['rgb/image_color', 'rgb/camera_info', 'depth_registered/image_raw', 'depth_registered/camera_info', 'depth_registered/points'],
                                             'openni2': ['rgb/image_rect_color', 'rgb/camera_info', 'depth_registered/image_raw', 'depth_registered/camera_info', 'depth_registered/points'],
                                             'freenect': ['rgb/image_rect_color', 'rgb/camera_info', 'depth_registered/image_raw', 'depth_registered/camera_info', 'depth_registered/points'],
                                             'realsense2': ['color/image_raw', 'color/camera_info', 'aligned_depth_to_color/image_raw', 'aligned_depth_to_color/camera_info', 'depth/color/points']}.get(driver) or {}['driver:=%s is not one of openni2, freenect, realsense2 (or empty)' % driver]) if sensor in ('', 'kinect') else {}['sensor:=%s is not kinect (or empty)' % sensor])"
       doc="internal: the driver preset's topic names (not to be set; an unknown driver:= fails here)"/>
  <arg name="bag" default="" doc="play this bag (with its clock) instead of live topics; empty: live sensor topics"/>
  <arg name="bag_rate" default="1.0" doc="rosbag play --rate"/>
  <arg name="bag_delay" default="2.0" doc="s before playing the bag, so that the graph is up"/>
  <arg name="loop" default="false" doc="true: play the bag again and again (rosbag play --loop; the tracker resets when time jumps back)"/>
  <arg name="bag_required" default="true" doc="true: the whole launch ends when the bag ends; false: the graph (and rviz) stay up after it"/>
  <arg name="use_sim_time" default="$(eval bag != '')" doc="true when a bag (played here or elsewhere) gives /clock; default: true when bag is set"/>
  <arg name="use_nodelets" default="true" doc="true: voxel filter, detector and tracker in one nodelet manager (zero copy); false: each in its own process"/>
  <arg name="manager" default="rgbd_people_tracking_manager" doc="name of the nodelet manager (global; one per host)"/>
  <arg name="start_manager" default="true" doc="false: load into a manager (named manager) started elsewhere, e.g. a camera driver's, for zero copy from the driver"/>
  <arg name="fixed_camera" default="false" doc="true: a camera that does not move (tripod, wall), no robot: the floor found by ground:= (default auto) becomes the fixed frame &lt;camera&gt;_floor, a static tf to the camera"/>
  <arg name="fixed_frame" default="$(eval camera + '_floor' if fixed_camera else 'odom')" doc="frame the detections and tracks are expressed in (z up, z = 0 on the floor); default: odom, &lt;camera&gt;_floor with fixed_camera:=true"/>
  <arg name="base_frame" default="base_link" doc="robot base frame whose z = 0 plane is the floor (ground:=tf)"/>
  <arg name="ground" default="$(eval 'auto' if fixed_camera else 'tf')" doc="where the floor comes from: tf (base_frame z = 0), estimate (RANSAC on a cloud), click (three points), file (ground_file), auto; default: tf, auto with fixed_camera:=true"/>
  <arg name="ground_file" default="" doc="yaml ground plane to load (ground:=file)"/>
  <arg name="sensor_height" default="-1" doc="ground:=estimate: the sensor's height over the floor (m); planes more than 0.5 m off are refused; -1: from tf, else unknown"/>
  <arg name="up_axis" default="" doc="ground:=estimate: the sensor's up axis in its optical frame (-y landscape, x or -x portrait); given with sensor_height, a level mount whose prior plane is used when no floor is in view; empty: -y, and no such prior"/>
  <arg name="portrait" default="false" doc="sensor mounted vertically (images turned upright)"/>
  <arg name="svm_file" default="" doc="PCL-format HOG SVM (yaml) instead of OpenCV's default people detector"/>
  <arg name="confidence_threshold" default="" doc="HOG score a cluster needs to be a detection; empty: config/people_detector.yaml's"/>
  <arg name="depth_images" default="$(eval sensor == 'kinect' or driver == 'realsense2')" doc="true: voxels straight from depth_registered/image_raw + camera_info + rgb/image_color (no XYZRGB cloud); default: true for sensor:=kinect and driver:=realsense2"/>
  <arg name="voxel_filter" default="rgbd_people_tracking/voxel_filter" doc="voxel filter nodelet: rgbd_people_tracking/voxel_filter or pcl/VoxelGrid"/>
  <arg name="rviz" default="false" doc="open rviz with config/tracking.rviz"/>
  <arg name="follower" default="false" doc="start the person follower (publishes /cmd_vel)"/>
  <arg name="target_id" default="-1" doc="follower: the track id to follow; -1 = the nearest person in front"/>
  <arg name="output" default="log" doc="log or screen: where the nodes print"/>
  <arg name="respawn" default="true" doc="a stage (or the manager) that dies is started again; nodelets are loaded again"/>
  <arg name="respawn_delay" default="0.5" doc="s before a dead process is started again"/>
  <arg name="tracks_file" default="" doc="write /tracker/results to this NAME.tracks.txt (evaluator format); empty: none"/>
  <arg name="frames_file" default="$(eval bag[:-4] + '.frames.txt' if bag.endswith('.bag') else '')" doc="frame list for tracks_file (a scenario's NAME.frames.txt); default: beside the bag"/>

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>
  <node if="$(eval bag != '')" pkg="rosbag" type="play" name="player" output="$(arg output)"
        required="$(arg bag_required)"
        args="$(eval '--clock --quiet --delay=%s --rate=%s %s%s' % (arg('bag_delay'), arg('bag_rate'), '--loop ' if loop else '', bag))"/>

  <node if="$(eval use_nodelets and start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager"
        output="$(arg output)" respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)">
    <param name="num_worker_threads" value="4"/>
  </node>

  <include file="$(find rgbd_people_tracking)/launch/detection_module.launch">
    <arg name="camera" value="$(arg camera)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="use_nodelets" value="$(arg use_nodelets)"/>
    <arg name="fixed_frame" value="$(arg fixed_frame)"/>
    <arg name="base_frame" value="$(arg base_frame)"/>
    <arg name="ground" value="$(arg ground)"/>
    <arg name="ground_file" value="$(arg ground_file)"/>
    <arg name="sensor_height" value="$(arg sensor_height)"/>
    <arg name="up_axis" value="$(arg up_axis)"/>
    <arg name="portrait" value="$(arg portrait)"/>
    <arg name="svm_file" value="$(arg svm_file)"/>
    <arg name="confidence_threshold" value="$(arg confidence_threshold)"/>
    <arg name="depth_images" value="$(arg depth_images)"/>
    <arg name="voxel_filter" value="$(arg voxel_filter)"/>
    <arg name="kinect_driver" value="$(eval sensor == 'kinect')"/>
    <arg name="fixed_camera" value="$(arg fixed_camera)"/>
    <arg name="rgb_image" value="$(eval driver_topics.split()[0])"/>
    <arg name="rgb_info" value="$(eval driver_topics.split()[1])"/>
    <arg name="depth_image" value="$(eval driver_topics.split()[2])"/>
    <arg name="depth_info" value="$(eval driver_topics.split()[3])"/>
    <arg name="cloud" value="$(eval driver_topics.split()[4])"/>
    <arg name="respawn" value="$(arg respawn)"/>
    <arg name="respawn_delay" value="$(arg respawn_delay)"/>
    <arg name="output" value="$(arg output)"/>
  </include>

  <include file="$(find rgbd_people_tracking)/launch/tracker.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="use_nodelets" value="$(arg use_nodelets)"/>
    <arg name="fixed_frame" value="$(arg fixed_frame)"/>
    <arg name="image_topic" value="$(eval '/%s/%s' % (camera, driver_topics.split()[0]))"/>
    <arg name="respawn" value="$(arg respawn)"/>
    <arg name="respawn_delay" value="$(arg respawn_delay)"/>
    <arg name="output" value="$(arg output)"/>
  </include>

  <!-- not respawned: a new record_tracks would start the file again without the rows before the crash -->
  <node if="$(eval tracks_file != '')" pkg="rgbd_people_tracking" type="record_tracks" name="record_tracks"
        output="$(arg output)">
    <param name="tracks_file" value="$(arg tracks_file)"/>
    <param name="frames_file" value="$(arg frames_file)"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find rgbd_people_tracking)/config/tracking.rviz"/>

  <node if="$(arg follower)" pkg="rgbd_people_tracking" type="person_follower" name="person_follower"
        output="$(arg output)">
    <rosparam file="$(find rgbd_people_tracking)/config/follower.yaml" command="load"/>
    <param name="initial_target_id" value="$(arg target_id)"/>
  </node>
</launch>
