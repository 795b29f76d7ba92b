// ROS side of the detection path from images: subscribes the registered depth image, its
// camera_info and the RGB image (synchronised), builds the voxels straight from them
// (VoxelFilter::filterDepthImage, no XYZRGB cloud) and publishes the voxel cloud the voxel_filter
// nodelet publishes, as a shared pointer (zero copy into a detector in the same manager).
#pragma once

#include <memory>
#include <message_filters/subscriber.h>
#include <message_filters/sync_policies/approximate_time.h>
#include <message_filters/synchronizer.h>
#include <mutex>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <string>

#include "rgbd_people_tracking/detection/voxel_filter.h"
#include "rgbd_people_tracking/ros/input_guard.h"
#include "rgbd_people_tracking/ros/log_throttle.h"
#include "rgbd_people_tracking/ros/voxel_filter_reconfigure.h"

namespace rgbd_people_tracking
{
// What the depth path needs beyond a readable Image and CameraInfo (InputGuard's checks): a depth
// encoding it understands (16UC1 mm or 32FC1 m) in the host's byte order, camera_info for the depth
// image's size with a finite projection, an RGB encoding cv_bridge turns into bgr8.
InputCheck depthFrameProblem(const sensor_msgs::Image& depth, const sensor_msgs::CameraInfo& info,
                             const sensor_msgs::Image& rgb);

class DepthImageVoxelFilterRos
{
public:
  // Topics relative to `nh` (the sensor namespace): depth_registered/image_raw (16UC1 mm or
  // 32FC1 m), depth_registered/camera_info, rgb/image_color in; `~output` out (voxel_grid/output
  // when the node is named voxel_grid, as the cloud path's). Parameters: config/voxel_filter.yaml,
  // and ~queue_size (synchroniser queue, default 5).
  DepthImageVoxelFilterRos(ros::NodeHandle nh, ros::NodeHandle private_nh);

private:
  using SyncPolicy =
      message_filters::sync_policies::ApproximateTime<sensor_msgs::Image, sensor_msgs::CameraInfo, sensor_msgs::Image>;

  using ImageEvent = ros::MessageEvent<const sensor_msgs::Image>;
  using CameraInfoEvent = ros::MessageEvent<const sensor_msgs::CameraInfo>;
  // Events, not bare messages, so a refusal can name the sender.
  void imagesCallback(const ImageEvent& depth, const CameraInfoEvent& info, const ImageEvent& rgb);
  // Reports `subscriber`'s input (of ROS type `type`) when it stays silent.
  template <typename Message>
  void watchInput(message_filters::Subscriber<Message>& subscriber, const std::string& type);

  ros::NodeHandle nh_, private_nh_;
  message_filters::Subscriber<sensor_msgs::Image> depth_sub_, rgb_sub_;
  message_filters::Subscriber<sensor_msgs::CameraInfo> info_sub_;
  std::unique_ptr<message_filters::Synchronizer<SyncPolicy>> sync_;
  ros::Publisher output_pub_;
  std::mutex mutex_;
  LogThrottle throttle_;  // this instance's warnings, throttled per kind
  VoxelFilter filter_;
  std::unique_ptr<VoxelFilterReconfigure> reconfigure_;
  std::shared_ptr<InputGuard> guard_;  // refusals logged per input and kind, counted on /diagnostics
};
}  // namespace rgbd_people_tracking
