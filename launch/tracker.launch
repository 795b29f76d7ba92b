<!-- The tracker, fusing every sensor's /detector/output. -->
<launch>
  <arg name="manager" default="rgbd_people_tracking_manager"/>
  <arg name="use_nodelets" default="true"/>
  <arg name="fixed_frame" default="odom"/>
  <arg name="image_topic" default="/camera/rgb/image_color"/>  <!-- drawn on /tracker/image -->
  <arg name="respawn" default="false"/>
  <arg name="output" default="log"/>

  <node pkg="nodelet" type="nodelet" name="tracker" output="$(arg output)" respawn="$(arg respawn)"
        args="$(eval ('load rgbd_people_tracking/tracker /' + manager) if use_nodelets else 'standalone rgbd_people_tracking/tracker')">
    <rosparam file="$(find rgbd_people_tracking)/config/tracker.yaml" command="load"/>
    <param name="fixed_frame" value="$(arg fixed_frame)"/>
    <param name="image_topic" value="$(arg image_topic)"/>
  </node>
</launch>
