cmake_minimum_required(VERSION 3.16)
project(rgbd_people_tracking)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

find_package(catkin REQUIRED COMPONENTS
  roscpp rospy nodelet pluginlib bondcpp std_msgs std_srvs sensor_msgs geometry_msgs visualization_msgs
  diagnostic_msgs tf2_msgs pcl_conversions pcl_ros tf2 tf2_ros tf2_eigen
  cv_bridge message_filters dynamic_reconfigure rosbag message_generation)
find_package(PCL 1.10 REQUIRED COMPONENTS common io filters search segmentation sample_consensus features people)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs objdetect highgui)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Boost REQUIRED COMPONENTS program_options)  # the C++ tools' command lines

catkin_python_setup()

add_message_files(FILES Detection.msg DetectionArray.msg GroundPlaneStamped.msg Track.msg TrackArray.msg)
generate_messages(DEPENDENCIES std_msgs geometry_msgs sensor_msgs)

generate_dynamic_reconfigure_options(
  cfg/VoxelFilter.cfg
  cfg/PeopleDetector.cfg
  cfg/Tracker.cfg)

# pluginlib quirk on Debian (see cmake/50.debian_pluginlib.sh.in).
set(DEBIAN_PLUGIN_PREFIX ${CMAKE_BINARY_DIR}/debian_plugin_prefix)  # not under share/: rosrun searches there
file(MAKE_DIRECTORY ${DEBIAN_PLUGIN_PREFIX})
execute_process(COMMAND ${CMAKE_COMMAND} -E create_symlink /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} ${DEBIAN_PLUGIN_PREFIX}/lib)
catkin_add_env_hooks(50.debian_pluginlib SHELLS sh DIRECTORY ${PROJECT_SOURCE_DIR}/cmake SKIP_INSTALL)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES rgbd_people_tracking_detection rgbd_people_tracking_tracking rgbd_people_tracking_ros
  CATKIN_DEPENDS roscpp nodelet std_msgs std_srvs sensor_msgs geometry_msgs visualization_msgs diagnostic_msgs
    pcl_conversions pcl_ros tf2_ros cv_bridge message_filters dynamic_reconfigure message_runtime
  DEPENDS PCL OpenCV)

include_directories(include ${catkin_INCLUDE_DIRS} ${PCL_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR})
add_definitions(${PCL_DEFINITIONS})

# One library per layer. Each globs its own folder, so adding a source file needs no edit here.
# Layer 1: ROS-free core (PCL, OpenCV, Eigen, yaml-cpp only).
file(GLOB DETECTION_SOURCES CONFIGURE_DEPENDS src/detection/*.cpp)
add_library(rgbd_people_tracking_detection ${DETECTION_SOURCES})
target_link_libraries(rgbd_people_tracking_detection ${PCL_LIBRARIES} ${OpenCV_LIBS} yaml-cpp)

file(GLOB TRACKING_SOURCES CONFIGURE_DEPENDS src/tracking/*.cpp)
add_library(rgbd_people_tracking_tracking ${TRACKING_SOURCES})
target_link_libraries(rgbd_people_tracking_tracking ${OpenCV_LIBS})

# Layer 2: thin ROS wrappers (subscriptions, publishers, tf2, parameters).
file(GLOB ROS_SOURCES CONFIGURE_DEPENDS src/ros/*.cpp)
add_library(rgbd_people_tracking_ros ${ROS_SOURCES})
add_dependencies(rgbd_people_tracking_ros ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)
target_link_libraries(rgbd_people_tracking_ros
  rgbd_people_tracking_detection rgbd_people_tracking_tracking ${catkin_LIBRARIES} yaml-cpp)

# Layer 3: nodelets of a few lines each (the "nodes" mode runs them with `nodelet standalone`).
file(GLOB NODELET_SOURCES CONFIGURE_DEPENDS src/nodelets/*.cpp)
add_library(rgbd_people_tracking_nodelets ${NODELET_SOURCES})
target_link_libraries(rgbd_people_tracking_nodelets rgbd_people_tracking_ros ${catkin_LIBRARIES})

# Kinect v1 driver on Debian's libfreenect: the ROS-free device core and its nodelet, in libraries
# of their own so that only the driver links libfreenect (and fakenect's can stand in for it).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBFREENECT IMPORTED_TARGET libfreenect)
if(LIBFREENECT_FOUND)
  add_library(rgbd_people_tracking_kinect src/kinect/kinect_depth.cpp src/kinect/kinect_device.cpp)
  target_link_libraries(rgbd_people_tracking_kinect PkgConfig::LIBFREENECT)
  add_library(rgbd_people_tracking_kinect_nodelet src/kinect/kinect_driver_nodelet.cpp)
  target_link_libraries(rgbd_people_tracking_kinect_nodelet rgbd_people_tracking_kinect rgbd_people_tracking_ros
    ${catkin_LIBRARIES})
  install(TARGETS rgbd_people_tracking_kinect rgbd_people_tracking_kinect_nodelet
    ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
else()
  message(WARNING "libfreenect not found (apt-get install libfreenect-dev): no rgbd_people_tracking/kinect_driver")
endif()

# ROS nodes (src/nodes/NAME.cpp: ground_initialization, nodelet_loader) and the user's command-line
# tools (src/tools/NAME.cpp: track_bag, pcd_to_bag, detect_cloud) each become
# `rosrun rgbd_people_tracking NAME`, in the devel and the install space.
file(GLOB TOOL_SOURCES CONFIGURE_DEPENDS src/nodes/*.cpp src/tools/*.cpp)
set(PRODUCT_EXECUTABLES)
foreach(tool_source ${TOOL_SOURCES})
  get_filename_component(tool ${tool_source} NAME_WE)
  add_executable(${tool} ${tool_source})
  add_dependencies(${tool} ${PROJECT_NAME}_generate_messages_cpp)
  target_link_libraries(${tool} rgbd_people_tracking_ros rgbd_people_tracking_detection
    rgbd_people_tracking_tracking ${catkin_LIBRARIES} ${PCL_LIBRARIES} ${OpenCV_LIBS} Boost::program_options)
  list(APPEND PRODUCT_EXECUTABLES ${tool})
endforeach()

# rospy nodes (scripts/NAME: two-line shims over src/rgbd_people_tracking).
catkin_install_python(PROGRAMS scripts/person_follower DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(TARGETS rgbd_people_tracking_detection rgbd_people_tracking_tracking rgbd_people_tracking_ros
  rgbd_people_tracking_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS ${PRODUCT_EXECUTABLES} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY launch config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES nodelets.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# Test, measurement and demo tooling (test/tooling): the Python package rgbd_people_tracking_tooling
# (renderer, scenarios, evaluator, multi-host runs, the follower's simulation), its rospy nodes and
# command-line tools (test/tooling/scripts) and the C++ benchmarks (test/tooling/benchmarks). All of
# it runs from the devel space (`rosrun rgbd_people_tracking render_scenario`, `make demo`,
# `make bench`); none of it is installed unless the package is built with -DINSTALL_TOOLING=ON.
option(INSTALL_TOOLING "also install the test and measurement tooling of test/tooling" OFF)
set(TOOLING_DIR ${PROJECT_SOURCE_DIR}/test/tooling)
file(GLOB TOOLING_BENCHMARK_SOURCES CONFIGURE_DEPENDS test/tooling/benchmarks/*.cpp)
set(TOOLING_EXECUTABLES)
foreach(benchmark_source ${TOOLING_BENCHMARK_SOURCES})
  get_filename_component(benchmark ${benchmark_source} NAME_WE)
  add_executable(${benchmark} ${benchmark_source})
  target_link_libraries(${benchmark} rgbd_people_tracking_detection rgbd_people_tracking_tracking
    ${PCL_LIBRARIES} ${OpenCV_LIBS} Boost::program_options)
  list(APPEND TOOLING_EXECUTABLES ${benchmark})
endforeach()
# A nodelet manager that plays a bag inside its own process (the architecture benchmark's sensors
# in the manager).
add_executable(manager_with_player test/tooling/nodes/manager_with_player.cpp)
target_link_libraries(manager_with_player ${catkin_LIBRARIES} Boost::program_options)
list(APPEND TOOLING_EXECUTABLES manager_with_player)
file(GLOB TOOLING_SCRIPTS CONFIGURE_DEPENDS test/tooling/scripts/*)
catkin_add_env_hooks(60.rgbd_people_tracking_tooling SHELLS sh DIRECTORY ${PROJECT_SOURCE_DIR}/cmake SKIP_INSTALL)
if(INSTALL_TOOLING)
  catkin_install_python(PROGRAMS ${TOOLING_SCRIPTS} DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  install(TARGETS ${TOOLING_EXECUTABLES} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  install(DIRECTORY ${TOOLING_DIR}/rgbd_people_tracking_tooling DESTINATION ${CATKIN_GLOBAL_PYTHON_DESTINATION}
    PATTERN __pycache__ EXCLUDE)
  install(DIRECTORY ${TOOLING_DIR}/scenarios DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/tooling)
else()
  # The devel-space relays catkin_install_python would write, without its install rule.
  foreach(script ${TOOLING_SCRIPTS})
    get_filename_component(script_name ${script} NAME)
    set(PYTHON_SCRIPT ${script})
    atomic_configure_file(${catkin_EXTRAS_DIR}/templates/script.py.in
      ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}/${script_name} @ONLY)
  endforeach()
endif()

if(CATKIN_ENABLE_TESTING)
  # The workspace links to the source tree; ../shared is beside the real checkout.
  get_filename_component(REAL_SOURCE_DIR ${PROJECT_SOURCE_DIR} REALPATH)
  # test/unit/<layer>/test_NAME.cpp: gtest on the ROS-free core, linking only that layer's library
  # (ros: the wrappers' ROS-side rules without a master, e.g. the frame pipeline's).
  set(UNIT_TEST_LAYERS detection tracking ros)
  if(TARGET rgbd_people_tracking_kinect)
    list(APPEND UNIT_TEST_LAYERS kinect)
  endif()
  foreach(layer ${UNIT_TEST_LAYERS})
    file(GLOB UNIT_TEST_SOURCES CONFIGURE_DEPENDS test/unit/${layer}/test_*.cpp)
    foreach(test_source ${UNIT_TEST_SOURCES})
      get_filename_component(test_name ${test_source} NAME_WE)
      catkin_add_gtest(${test_name} ${test_source} WORKING_DIRECTORY ${REAL_SOURCE_DIR})
      if(TARGET ${test_name})
        target_compile_definitions(${test_name} PRIVATE
          SOURCE_DIR="${REAL_SOURCE_DIR}" SHARED_DATA_DIR="${REAL_SOURCE_DIR}/../shared/data")
        target_link_libraries(${test_name} rgbd_people_tracking_${layer})
      endif()
    endforeach()
  endforeach()

  # test/rostest/NAME.test: the ROS graph, with a real master (rostest).
  find_package(rostest REQUIRED)
  file(GLOB ROSTESTS CONFIGURE_DEPENDS test/rostest/*.test)
  foreach(rostest_file ${ROSTESTS})
    add_rostest(${rostest_file})
  endforeach()

  # Every launch file parses and names only packages and nodes that exist (roslaunch-check).
  find_package(roslaunch REQUIRED)
  file(GLOB LAUNCH_FILES CONFIGURE_DEPENDS launch/*.launch)
  foreach(launch_file ${LAUNCH_FILES})
    roslaunch_add_file_check(${launch_file})
  endforeach()
endif()
