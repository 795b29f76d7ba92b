#include <memory>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include "rgbd_people_tracking/ros/depth_image_voxel_filter_ros.h"

namespace rgbd_people_tracking
{
class DepthImageVoxelFilterNodelet : public nodelet::Nodelet
{
  void onInit() override
  {
    filter_ = std::make_unique<DepthImageVoxelFilterRos>(getNodeHandle(), getPrivateNodeHandle());
  }
  std::unique_ptr<DepthImageVoxelFilterRos> filter_;
};
}  // namespace rgbd_people_tracking

PLUGINLIB_EXPORT_CLASS(rgbd_people_tracking::DepthImageVoxelFilterNodelet, nodelet::Nodelet)
