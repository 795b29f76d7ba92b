// ROS side of the voxel filter: subscribes an organized XYZRGB cloud, publishes the voxel cloud
// (as a shared pointer, so nodelets in one manager pass it without copies).
#pragma once

#include <memory>
#include <mutex>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>

#include "rgbd_people_tracking/detection/voxel_filter.h"
#include "rgbd_people_tracking/ros/cloud_types.h"
#include "rgbd_people_tracking/ros/input_guard.h"
#include "rgbd_people_tracking/ros/log_throttle.h"
#include "rgbd_people_tracking/ros/voxel_filter_reconfigure.h"

namespace rgbd_people_tracking
{
class VoxelFilterRos
{
public:
  // Topics: `~input` (in; launch files remap it to depth_registered/points), `~output` (out),
  // the same names as pcl_ros's pcl/VoxelGrid so either can be used.
  VoxelFilterRos(ros::NodeHandle nh, ros::NodeHandle private_nh);

private:
  void cloudCallback(const ros::MessageEvent<const sensor_msgs::PointCloud2>& event);

  ros::NodeHandle nh_, private_nh_;
  ros::Subscriber cloud_sub_;
  ros::Publisher output_pub_;
  std::shared_ptr<InputGuard> input_guard_;
  std::mutex mutex_;
  LogThrottle throttle_;  // this instance's warnings, throttled per kind
  VoxelFilter filter_;
  std::unique_ptr<VoxelFilterReconfigure> reconfigure_;
};
}  // namespace rgbd_people_tracking
