// The voxel filter nodelets' parameters: read from ~parameters (config/voxel_filter.yaml) at start
// and live from dynamic_reconfigure afterwards, applied to the filter under the caller's mutex.
#pragma once

#include <memory>
#include <mutex>
#include <ros/ros.h>
#include <string>

#include "rgbd_people_tracking/VoxelFilterConfig.h"
#include "rgbd_people_tracking/detection/voxel_filter.h"
#include "rgbd_people_tracking/ros/reconfigure_forwarder.h"

namespace rgbd_people_tracking
{
class VoxelFilterReconfigure
{
public:
  // `filter` and `mutex` must outlive this; `log_name` prefixes the messages about bad values.
  VoxelFilterReconfigure(ros::NodeHandle private_nh, VoxelFilter& filter, std::mutex& mutex, std::string log_name);

private:
  std::unique_ptr<ReconfigureForwarder<VoxelFilterConfig, VoxelFilterParams>> forwarder_;
};
}  // namespace rgbd_people_tracking
