#include "rgbd_people_tracking/ros/voxel_filter_reconfigure.h"

#include "rgbd_people_tracking/ros/parameters.h"

namespace rgbd_people_tracking
{
VoxelFilterReconfigure::VoxelFilterReconfigure(ros::NodeHandle private_nh, VoxelFilter& filter, std::mutex& mutex,
                                               std::string log_name)
  : filter_(filter), mutex_(mutex), log_name_(std::move(log_name))
{
  const VoxelFilterParams p = loadVoxelFilterParams(ParamReader(private_nh));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    filter_.setParams(p);
  }
  server_ = std::make_unique<dynamic_reconfigure::Server<VoxelFilterConfig>>(server_mutex_, private_nh);
  VoxelFilterConfig initial;
  initial.voxel_size = p.voxel_size;
  initial.min_depth = p.min_depth;
  initial.max_depth = p.max_depth;
  server_->updateConfig(initial);
  server_->setCallback(
      boost::bind(&VoxelFilterReconfigure::reconfigure, this, boost::placeholders::_1, boost::placeholders::_2));
}

void VoxelFilterReconfigure::reconfigure(VoxelFilterConfig& config, uint32_t)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (config.max_depth <= config.min_depth)
  {
    ROS_ERROR("%s: max_depth must exceed min_depth; keeping the previous range", log_name_.c_str());
    config.min_depth = filter_.params().min_depth;
    config.max_depth = filter_.params().max_depth;
  }
  VoxelFilterParams p;
  p.voxel_size = config.voxel_size;
  p.min_depth = config.min_depth;
  p.max_depth = config.max_depth;
  filter_.setParams(p);
}
}  // namespace rgbd_people_tracking
