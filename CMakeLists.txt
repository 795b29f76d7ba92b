cmake_minimum_required(VERSION 3.16)
project(rgbd_people_tracking)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

find_package(catkin REQUIRED COMPONENTS
  roscpp rospy nodelet pluginlib std_msgs std_srvs sensor_msgs geometry_msgs visualization_msgs diagnostic_msgs
  pcl_conversions pcl_ros tf2 tf2_ros tf2_eigen tf2_sensor_msgs tf2_geometry_msgs
  cv_bridge image_transport message_filters dynamic_reconfigure rosbag message_generation)
find_package(PCL 1.10 REQUIRED COMPONENTS common io filters search segmentation sample_consensus features people)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs objdetect highgui)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)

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
  CATKIN_DEPENDS roscpp nodelet std_msgs sensor_msgs geometry_msgs visualization_msgs message_runtime
  DEPENDS PCL OpenCV)

include_directories(include ${catkin_INCLUDE_DIRS} ${PCL_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR})
add_definitions(${PCL_DEFINITIONS})

# One library per layer. Each globs its own folder, so adding a source file needs no edit here.
# Layer 1: ROS-free core (PCL, OpenCV, Eigen only).
file(GLOB DETECTION_SOURCES CONFIGURE_DEPENDS src/detection/*.cpp)
add_library(rgbd_people_tracking_detection ${DETECTION_SOURCES})
target_link_libraries(rgbd_people_tracking_detection ${PCL_LIBRARIES} ${OpenCV_LIBS})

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

# ROS nodes (src/nodes/NAME.cpp) and command-line tools (src/tools/NAME.cpp) each become
# `rosrun rgbd_people_tracking NAME`.
file(GLOB TOOL_SOURCES CONFIGURE_DEPENDS src/nodes/*.cpp src/tools/*.cpp)
foreach(tool_source ${TOOL_SOURCES})
  get_filename_component(tool ${tool_source} NAME_WE)
  add_executable(${tool} ${tool_source})
  add_dependencies(${tool} ${PROJECT_NAME}_generate_messages_cpp)
  target_link_libraries(${tool} rgbd_people_tracking_ros rgbd_people_tracking_detection
    rgbd_people_tracking_tracking ${catkin_LIBRARIES} ${PCL_LIBRARIES} ${OpenCV_LIBS})
endforeach()

file(GLOB PYTHON_SCRIPTS CONFIGURE_DEPENDS scripts/*)
if(PYTHON_SCRIPTS)
  catkin_install_python(PROGRAMS ${PYTHON_SCRIPTS} DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()

install(TARGETS rgbd_people_tracking_detection rgbd_people_tracking_tracking rgbd_people_tracking_ros
  rgbd_people_tracking_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY launch config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES nodelets.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # The workspace links to the source tree; ../shared is beside the real checkout.
  get_filename_component(REAL_SOURCE_DIR ${PROJECT_SOURCE_DIR} REALPATH)
  # test/unit/<layer>/test_NAME.cpp: gtest on the ROS-free core, linking only that layer's library
  # (ros: the wrappers' ROS-side rules without a master, e.g. the frame pipeline's).
  foreach(layer detection tracking ros)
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
endif()
