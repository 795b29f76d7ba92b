// Log throttling per stage instance and per kind of message. ROS_*_THROTTLE keeps one timer per
// line of code, shared by every nodelet in the process, so three detectors in one manager would
// silence each other's warnings, and one line's warning would hide the same line's about another
// input. Each stage instance owns a LogThrottle instead; a kind is a short name such as "no_image".
#pragma once

#include <cstdio>
#include <mutex>
#include <ros/console.h>
#include <string>

#include "rgbd_people_tracking/common/kind_throttle.h"

namespace rgbd_people_tracking
{
class LogThrottle
{
public:
  // Whether a message of `kind` may be logged at `now` (s): the first one, then at most one per
  // `period` s. `suppressed` gets the number held back since the last one logged.
  bool allow(const std::string& kind, double period, double now, long* suppressed = nullptr);
  // The same on the wall clock.
  bool allow(const std::string& kind, double period, long* suppressed = nullptr);

  // Logs printf-style at `level` unless throttled, telling how many of the kind were held back.
  template <typename... Args>
  void log(ros::console::levels::Level level, const std::string& kind, double period, const char* format, Args... args)
  {
    long suppressed = 0;
    if (!allow(kind, period, &suppressed))
      return;
    const std::string more =
        suppressed > 0 ? " [" + std::to_string(suppressed) + " more since the last]" : std::string();
    char text[2048];
    std::snprintf(text, sizeof(text), format, args...);
    ROS_LOG(level, ROSCONSOLE_DEFAULT_NAME, "%s%s", text, more.c_str());
  }
  template <typename... Args>
  void warn(const std::string& kind, double period, const char* format, Args... args)
  {
    log(ros::console::levels::Warn, kind, period, format, args...);
  }
  template <typename... Args>
  void error(const std::string& kind, double period, const char* format, Args... args)
  {
    log(ros::console::levels::Error, kind, period, format, args...);
  }

private:
  std::mutex mutex_;
  KindThrottle<> kinds_;
};
}  // namespace rgbd_people_tracking
