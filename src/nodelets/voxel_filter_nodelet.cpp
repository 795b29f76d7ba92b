#include <memory>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include "rgbd_people_tracking/ros/voxel_filter_ros.h"

namespace rgbd_people_tracking
{
class VoxelFilterNodelet : public nodelet::Nodelet
{
  void onInit() override { filter_ = std::make_unique<VoxelFilterRos>(getNodeHandle(), getPrivateNodeHandle()); }
  std::unique_ptr<VoxelFilterRos> filter_;
};
}  // namespace rgbd_people_tracking

PLUGINLIB_EXPORT_CLASS(rgbd_people_tracking::VoxelFilterNodelet, nodelet::Nodelet)
