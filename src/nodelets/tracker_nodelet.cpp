#include <memory>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include "rgbd_people_tracking/ros/tracker_ros.h"

namespace rgbd_people_tracking
{
class TrackerNodelet : public nodelet::Nodelet
{
  void onInit() override { tracker_ = std::make_unique<TrackerRos>(getNodeHandle(), getPrivateNodeHandle()); }
  std::unique_ptr<TrackerRos> tracker_;
};
}  // namespace rgbd_people_tracking

PLUGINLIB_EXPORT_CLASS(rgbd_people_tracking::TrackerNodelet, nodelet::Nodelet)
