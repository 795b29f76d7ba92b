<!-- The tracker, fusing every sensor's /detector/output. With use_nodelets it loads into `manager`
     through nodelet_loader (loaded again whenever the manager is respawned), otherwise it runs alone
     (`nodelet standalone`). A respawned tracker continues the track ids (kept on the parameter
     server, ~restart_state) and reports the restart on /diagnostics. -->
<launch>
  <arg name="manager" default="rgbd_people_tracking_manager"/>
  <arg name="use_nodelets" default="true"/>
  <arg name="fixed_frame" default="odom"/>
  <arg name="image_topic" default="/camera/rgb/image_color"/>  <!-- drawn on /tracker/image -->
  <arg name="respawn" default="false"/>
  <arg name="respawn_delay" default="0.5"/>             <!-- s before a crashed tracker is restarted -->
  <arg name="output" default="log"/>

  <node pkg="$(eval 'rgbd_people_tracking' if use_nodelets else 'nodelet')"
        type="$(eval 'nodelet_loader' if use_nodelets else 'nodelet')" name="tracker" output="$(arg output)"
        respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)"
        args="$(eval ('rgbd_people_tracking/tracker /' + manager) if use_nodelets else 'standalone rgbd_people_tracking/tracker')">
    <rosparam file="$(find rgbd_people_tracking)/config/tracker.yaml" command="load"/>
    <param name="fixed_frame" value="$(arg fixed_frame)"/>
    <param name="image_topic" value="$(arg image_topic)"/>
  </node>
</launch>
