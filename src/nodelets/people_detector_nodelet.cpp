#include <memory>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include "rgbd_people_tracking/ros/people_detector_ros.h"

namespace rgbd_people_tracking
{
class PeopleDetectorNodelet : public nodelet::Nodelet
{
  void onInit() override { detector_ = std::make_unique<PeopleDetectorRos>(getNodeHandle(), getPrivateNodeHandle()); }
  std::unique_ptr<PeopleDetectorRos> detector_;
};
}  // namespace rgbd_people_tracking

PLUGINLIB_EXPORT_CLASS(rgbd_people_tracking::PeopleDetectorNodelet, nodelet::Nodelet)
