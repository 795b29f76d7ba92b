// PCL 1.13 uses std::shared_ptr, roscpp boost::shared_ptr: clouds crossing topics (through
// pcl_ros's serialization, zero-copy inside one nodelet manager) use these.
#pragma once

#include <boost/shared_ptr.hpp>
#include <pcl_ros/point_cloud.h>  // message traits and serialization of pcl::PointCloud

#include "rgbd_people_tracking/detection/types.h"

namespace rgbd_people_tracking
{
using RosCloudPtr = boost::shared_ptr<Cloud>;
using RosCloudConstPtr = boost::shared_ptr<const Cloud>;
}  // namespace rgbd_people_tracking
