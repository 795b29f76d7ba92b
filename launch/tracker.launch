<!-- The tracker, fusing every sensor's /detector/output. With use_nodelets it loads into `manager`
     through nodelet_loader (loaded again whenever the manager is respawned), otherwise it runs alone
     (`nodelet standalone`). A respawned tracker continues the track ids (kept on the parameter
     server, ~restart_state) and reports the restart on /diagnostics. -->
<launch>
  <arg name="manager" default="rgbd_people_tracking_manager" doc="name of the nodelet manager (global; one per host)"/>
  <arg name="use_nodelets" default="true" doc="true: voxel filter, detector and tracker in one nodelet manager (zero copy); false: each in its own process"/>
  <arg name="fixed_frame" default="odom" doc="frame the detections and tracks are expressed in (z up, z = 0 on the floor)"/>
  <arg name="image_topic" default="/camera/rgb/image_color" doc="RGB image /tracker/image draws the tracks on"/>
  <arg name="respawn" default="false" doc="a stage (or the manager) that dies is started again; nodelets are loaded again"/>
  <arg name="respawn_delay" default="0.5" doc="s before a dead process is started again"/>
  <arg name="output" default="log" doc="log or screen: where the nodes print"/>

  <node pkg="$(eval 'rgbd_people_tracking' if use_nodelets else 'nodelet')"
        type="$(eval 'nodelet_loader' if use_nodelets else 'nodelet')" name="tracker" output="$(arg output)"
        respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)"
        args="$(eval ('rgbd_people_tracking/tracker /' + manager) if use_nodelets else 'standalone rgbd_people_tracking/tracker')">
    <rosparam file="$(find rgbd_people_tracking)/config/tracker.yaml" command="load"/>
    <param name="fixed_frame" value="$(arg fixed_frame)"/>
    <remap from="detections" to="/detector/output"/>
    <remap if="$(eval image_topic != '')" from="image" to="$(arg image_topic)"/>
    <!-- no image to draw on (no camera): no image subscription -->
    <param if="$(eval image_topic == '')" name="image_topic" value=""/>
  </node>
</launch>
