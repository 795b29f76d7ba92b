#include "rgbd_people_tracking/ros/voxel_filter_reconfigure.h"

#include "rgbd_people_tracking/ros/parameters.h"

namespace rgbd_people_tracking
{
VoxelFilterReconfigure::VoxelFilterReconfigure(ros::NodeHandle private_nh, VoxelFilter& filter, std::mutex& mutex,
                                               std::string log_name)
{
  const VoxelFilterParams loaded = loadVoxelFilterParams(ParamReader(private_nh));
  {
    std::lock_guard<std::mutex> lock(mutex);
    filter.setParams(loaded);
  }
  auto apply = [&filter, &mutex, log_name](const VoxelFilterParams& requested, const VoxelFilterParams& previous)
  {
    const std::string problem = voxelFilterProblem(requested);
    if (!problem.empty())
    {
      ROS_ERROR("%s: %s; keeping the previous values", log_name.c_str(), problem.c_str());
      return previous;
    }
    std::lock_guard<std::mutex> lock(mutex);
    filter.setParams(requested);
    return requested;
  };
  forwarder_ = std::make_unique<ReconfigureForwarder<VoxelFilterConfig, VoxelFilterParams>>(
      private_nh, voxelFilterParamTable(), loaded, apply, log_name);
}
}  // namespace rgbd_people_tracking
