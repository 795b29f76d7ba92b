#include "rgbd_people_tracking/ros/log_throttle.h"

#include <ros/time.h>

namespace rgbd_people_tracking
{
bool LogThrottle::allow(const std::string& kind, double period, double now, long* suppressed)
{
  std::lock_guard<std::mutex> lock(mutex_);
  return kinds_.allow(kind, period, now, suppressed);
}

bool LogThrottle::allow(const std::string& kind, double period, long* suppressed)
{
  return allow(kind, period, ros::WallTime::now().toSec(), suppressed);
}
}  // namespace rgbd_people_tracking
