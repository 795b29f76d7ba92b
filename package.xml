<?xml version="1.0"?>
<package format="2">
  <name>rgbd_people_tracking</name>
  <version>0.1.0</version>
  <description>
    Real-time RGB-D people detection, tracking and following for a mobile robot on a CPU:
    voxel filter, ground-plane removal, clustering with head-based sub-clustering, HOG validation,
    an Unscented Kalman Filter and online AdaBoost colour classifier per person, joint-likelihood
    association, as nodelets sharing one manager (after Munaro et al., 2013).
  </description>
  <maintainer email="maintainers@rgbd-people-tracking.invalid">rgbd_people_tracking maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <!-- The product: nodelets, nodes, tools, launch files and the person follower. -->
  <depend>roscpp</depend>
  <depend>rospy</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>bondcpp</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>tf2_msgs</depend>
  <depend>pcl_conversions</depend>
  <depend>pcl_ros</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_eigen</depend>
  <depend>cv_bridge</depend>
  <depend>message_filters</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>rosbag</depend>
  <depend>libpcl-all-dev</depend>
  <depend>eigen</depend>
  <depend>libopencv-dev</depend>
  <depend>yaml-cpp</depend>
  <depend>libboost-program-options-dev</depend>
  <depend>libfreenect-dev</depend>

  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>depth_image_proc</exec_depend>
  <exec_depend>rviz</exec_depend>

  <!-- Tests and the tooling of test/tooling (not installed by default). Its PyPI packages without a
       rosdep key (rosbags, motmetrics) and the exact versions are in dependencies/requirements-tooling.txt;
       the Debian packages in dependencies/apt.txt. -->
  <test_depend>rostest</test_depend>
  <test_depend>roslaunch</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>rosbash</test_depend>
  <test_depend>rosnode</test_depend>
  <test_depend>rostopic</test_depend>
  <test_depend>rosgraph_msgs</test_depend>
  <build_depend>rosgraph_msgs</build_depend>  <!-- /clock of the tooling's manager_with_player -->
  <test_depend>nav_msgs</test_depend>
  <test_depend>python3-numpy</test_depend>
  <test_depend>python3-yaml</test_depend>
  <test_depend>python3-opencv</test_depend>
  <test_depend>libfreenect-bin</test_depend>  <!-- fakenect: the Kinect driver's test without hardware -->
  <test_depend>python3-scipy</test_depend>
  <test_depend>python3-matplotlib</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-flake8</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelets.xml"/>
  </export>
</package>
