// ROS side of the tracker: `detections` (every sensor's DetectionArray, remapped to /detector/output)
// and `image` in; ~results, ~poses, ~markers and ~image (/tracker/... for a node named tracker) out.
#pragma once

#include <deque>
#include <map>
#include <diagnostic_msgs/DiagnosticStatus.h>
#include <memory>
#include <mutex>
#include <string>
#include <vector>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "rgbd_people_tracking/DetectionArray.h"
#include "rgbd_people_tracking/TrackerConfig.h"
#include "rgbd_people_tracking/ros/input_guard.h"
#include "rgbd_people_tracking/ros/parameters.h"
#include "rgbd_people_tracking/ros/reconfigure_forwarder.h"
#include "rgbd_people_tracking/ros/log_throttle.h"
#include "rgbd_people_tracking/ros/message_conversions.h"
#include "rgbd_people_tracking/ros/track_visualization.h"
#include "rgbd_people_tracking/tracking/tracker.h"

namespace rgbd_people_tracking
{
class TrackerRos
{
public:
  TrackerRos(ros::NodeHandle nh, ros::NodeHandle private_nh);

private:
  void detectionsCallback(const DetectionArray::ConstPtr& detections);
  void imageCallback(const ros::MessageEvent<const sensor_msgs::Image>& event);
  // Live parameters from dynamic_reconfigure: those in use afterwards.
  TrackerNodeParams reconfigure(const TrackerNodeParams& requested, const TrackerNodeParams& previous);
  void publishImage(const TrackArray& tracks, const DetectionArray& detections);
  // /diagnostics: one status per sensor seen, stale when it stops sending detections, and one for
  // the tracker itself (WARN for a while after a restart, saying when and what was lost).
  void publishDiagnostics(const ros::WallTimerEvent&);
  // Restart state on the parameter server (~restart_state/...), which outlives this process and the
  // nodelet manager: the next track id, the tracks a consumer could see, the sensors, a heartbeat.
  // A tracker finding it there continues the ids and reports the restart.
  void restoreAfterRestart();
  void saveRestartState(int next_track_id, const size_t* live_tracks, const std::vector<std::string>* sensors);
  // A restarted roscore forgets every registration while the nodes run on, unreachable for anything
  // new: noticed by its /run_id changing, reported (log, /diagnostics ERROR) instead of passing silently.
  void checkMaster(diagnostic_msgs::DiagnosticStatus& self);

  ros::NodeHandle nh_, private_nh_;
  std::string fixed_frame_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  ros::Subscriber detections_sub_, image_sub_;
  ros::Publisher results_pub_, poses_pub_, markers_pub_, image_pub_, diagnostics_pub_;
  ros::WallTimer diagnostics_timer_;
  InputGuard input_guard_;  // checks the images; its refusal counts join the diagnostics
  LogThrottle throttle_;    // this instance's warnings, throttled per kind
  double predicted_box_timeout_ = 0.0;
  double sensor_timeout_ = 1.0;  // wall-clock s without detections before a sensor is reported stale
  std::unique_ptr<ReconfigureForwarder<TrackerConfig, TrackerNodeParams>> reconfigure_;

  std::mutex mutex_;
  Tracker tracker_;
  TrackTrails trails_;
  BoxesShown boxes_shown_;  // per sensor, the tracks with a box in its last frame (hidden people)
  std::deque<sensor_msgs::ImageConstPtr> recent_images_;
  struct SensorStatus
  {
    ros::WallTime last_arrival;
    size_t frames = 0;
    size_t frames_at_last_report = 0;
    bool had_transform = false;  // a frame of it found sensor <- fixed frame in tf (see waitForTransform)
  };
  bool waitForTransform(const DetectionArray& detections);  // whether the transform is there
  std::map<std::string, SensorStatus> sensors_;
  ros::WallTime started_;
  std::string restart_report_;
  std::string master_run_id_, master_restart_report_;  // empty unless this tracker continues one that died
  std::mutex restart_state_mutex_;                     // guards the saved_ values (callbacks may run in parallel)
  int saved_next_track_id_ = 0;
  size_t saved_live_tracks_ = 0;
  size_t live_tracks_ = 0;  // in the last results (under mutex_)
};
}  // namespace rgbd_people_tracking
