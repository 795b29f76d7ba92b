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
#include "rgbd_people_tracking/ros/voxel_filter_reconfigure.h"

namespace rgbd_people_tracking
{
// Why a depth image, its camera_info or the RGB image cannot be read (encoding, width/height vs
// step vs data size, endianness, fx/fy not finite and positive, camera_info for another size);
// empty when they can. A local check of this nodelet until the wrappers share one for Image and CameraInfo.
std::string depthImagesProblem(const sensor_msgs::Image& depth, const sensor_msgs::CameraInfo& info,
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

  void imagesCallback(const sensor_msgs::ImageConstPtr& depth, const sensor_msgs::CameraInfoConstPtr& info,
                      const sensor_msgs::ImageConstPtr& rgb);
  void reportBadFrame(const std::string& problem);

  ros::NodeHandle nh_, private_nh_;
  message_filters::Subscriber<sensor_msgs::Image> depth_sub_, rgb_sub_;
  message_filters::Subscriber<sensor_msgs::CameraInfo> info_sub_;
  std::unique_ptr<message_filters::Synchronizer<SyncPolicy>> sync_;
  ros::Publisher output_pub_;
  std::mutex mutex_;
  VoxelFilter filter_;
  std::unique_ptr<VoxelFilterReconfigure> reconfigure_;
  std::string last_problem_;  // reportBadFrame's throttle (callbacks of one synchroniser are serial)
  ros::WallTime last_problem_time_;
};
}  // namespace rgbd_people_tracking
