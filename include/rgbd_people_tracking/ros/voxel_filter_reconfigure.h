// The voxel filter nodelets' parameters: read from ~parameters (config/voxel_filter.yaml) at start
// and live from dynamic_reconfigure afterwards, applied to the filter under the caller's mutex.
#pragma once

#include <boost/thread/recursive_mutex.hpp>
#include <dynamic_reconfigure/server.h>
#include <memory>
#include <mutex>
#include <ros/ros.h>
#include <string>

#include "rgbd_people_tracking/VoxelFilterConfig.h"
#include "rgbd_people_tracking/detection/voxel_filter.h"

namespace rgbd_people_tracking
{
class VoxelFilterReconfigure
{
public:
  // `filter` and `mutex` must outlive this; `log_name` prefixes the messages about bad values.
  VoxelFilterReconfigure(ros::NodeHandle private_nh, VoxelFilter& filter, std::mutex& mutex, std::string log_name);

private:
  void reconfigure(VoxelFilterConfig& config, uint32_t level);

  VoxelFilter& filter_;
  std::mutex& mutex_;
  std::string log_name_;
  boost::recursive_mutex server_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<VoxelFilterConfig>> server_;
};
}  // namespace rgbd_people_tracking
