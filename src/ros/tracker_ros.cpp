#include "rgbd_people_tracking/ros/tracker_ros.h"

#include <cmath>
#include <cv_bridge/cv_bridge.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <tf2_eigen/tf2_eigen.h>

#include "rgbd_people_tracking/ros/message_conversions.h"
#include "rgbd_people_tracking/ros/parameters.h"

namespace rgbd_people_tracking
{
namespace
{
constexpr size_t kImageCacheSize = 10;
}

TrackerRos::TrackerRos(ros::NodeHandle nh, ros::NodeHandle private_nh)
  : nh_(nh), private_nh_(private_nh), tf_listener_(tf_buffer_), tracker_(loadTrackerParams(ParamReader(private_nh)))
{
  const ParamReader params(private_nh_);
  fixed_frame_ = params.getString("fixed_frame", "odom");
  trails_ = TrackTrails(static_cast<size_t>(params.getInt("trail_length", 60, 2, 100000)));
  const std::string image_topic = params.getString("image_topic", "/camera/rgb/image_color");
  sensor_timeout_ = params.getDouble("sensor_timeout", sensor_timeout_, 0.05, 3600.0);
  predicted_box_timeout_ = loadPredictedBoxTimeout(params);

  tracker_.setWarningHandler([](const std::string& warning) { ROS_WARN_THROTTLE(5.0, "tracker: %s", warning.c_str()); });

  reconfigure_server_ = std::make_unique<dynamic_reconfigure::Server<TrackerConfig>>(reconfigure_mutex_, private_nh_);
  const TrackerParams& p = tracker_.params();
  TrackerConfig initial;
  initial.gate_distance = p.gate_distance;
  initial.max_association_distance = p.max_association_distance;
  initial.min_distance_new_track = p.min_distance_new_track;
  initial.min_evidence_new_track = p.min_evidence_new_track;
  initial.min_mean_evidence_to_confirm = p.min_mean_evidence_to_confirm;
  initial.min_evidence_update = p.min_evidence_update;
  initial.motion_weight = p.motion_weight;
  initial.appearance_weight = p.appearance_weight;
  initial.detector_weight = p.detector_weight;
  initial.delete_after = p.delete_after;
  reconfigure_server_->updateConfig(initial);
  reconfigure_server_->setCallback(boost::bind(&TrackerRos::reconfigure, this, boost::placeholders::_1,
                                               boost::placeholders::_2));

  results_pub_ = nh_.advertise<TrackArray>("/tracker/results", 10);
  markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("/tracker/markers", 10);
  image_pub_ = nh_.advertise<sensor_msgs::Image>("/tracker/image", 2);
  if (!image_topic.empty())
    image_sub_ = nh_.subscribe(image_topic, 5, &TrackerRos::imageCallback, this);
  detections_sub_ = nh_.subscribe("/detector/output", 20, &TrackerRos::detectionsCallback, this);
  diagnostics_pub_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
  diagnostics_timer_ = nh_.createWallTimer(ros::WallDuration(1.0), &TrackerRos::publishDiagnostics, this);
}

void TrackerRos::publishDiagnostics(const ros::WallTimerEvent&)
{
  diagnostic_msgs::DiagnosticArray array;
  array.header.stamp = ros::Time::now();
  const ros::WallTime now = ros::WallTime::now();
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& [frame, status] : sensors_)
  {
    diagnostic_msgs::DiagnosticStatus s;
    s.name = "rgbd_people_tracking: detections from " + frame;
    s.hardware_id = frame;
    const double silent = (now - status.last_arrival).toSec();
    if (silent > sensor_timeout_)
    {
      s.level = diagnostic_msgs::DiagnosticStatus::STALE;
      s.message = "no detections for " + std::to_string(static_cast<int>(silent)) + " s";
      ROS_WARN_THROTTLE(10.0, "tracker: sensor '%s' has sent no detections for %.1f s", frame.c_str(), silent);
    }
    else
    {
      s.level = diagnostic_msgs::DiagnosticStatus::OK;
      s.message = "receiving detections";
    }
    diagnostic_msgs::KeyValue rate;
    rate.key = "frames in the last second";
    rate.value = std::to_string(status.frames - status.frames_at_last_report);
    status.frames_at_last_report = status.frames;
    s.values.push_back(rate);
    array.status.push_back(s);
  }
  if (!array.status.empty())
    diagnostics_pub_.publish(array);
}

void TrackerRos::reconfigure(TrackerConfig& config, uint32_t)
{
  std::lock_guard<std::mutex> lock(mutex_);
  TrackerParams p = tracker_.params();
  p.gate_distance = config.gate_distance;
  p.max_association_distance = config.max_association_distance;
  p.min_distance_new_track = config.min_distance_new_track;
  p.min_evidence_new_track = config.min_evidence_new_track;
  p.min_mean_evidence_to_confirm = config.min_mean_evidence_to_confirm;
  p.min_evidence_update = config.min_evidence_update;
  p.motion_weight = config.motion_weight;
  p.appearance_weight = config.appearance_weight;
  p.detector_weight = config.detector_weight;
  p.delete_after = config.delete_after;
  tracker_.setParams(p);
}

void TrackerRos::imageCallback(const sensor_msgs::ImageConstPtr& image)
{
  std::lock_guard<std::mutex> lock(mutex_);
  recent_images_.push_back(image);
  while (recent_images_.size() > kImageCacheSize)
    recent_images_.pop_front();
}

void TrackerRos::detectionsCallback(const DetectionArray::ConstPtr& detections)
{
  ROS_DEBUG_NAMED("zero_copy", "tracker: receive detections %p stamp %lu", static_cast<const void*>(detections.get()),
                  static_cast<unsigned long>(detections->header.stamp.toNSec()));
  if (detections->header.frame_id != fixed_frame_)
  {
    ROS_WARN_THROTTLE(5.0, "tracker: detections from '%s' are in frame '%s', not the fixed frame '%s'; ignoring them",
                      detections->sensor_frame.c_str(), detections->header.frame_id.c_str(), fixed_frame_.c_str());
    return;
  }
  const double stamp = detections->header.stamp.toSec();
  Eigen::Isometry3d sensor_from_fixed;  // for the boxes of people this sensor should see but did not detect
  bool have_transform = false;
  try
  {
    sensor_from_fixed = tf2::transformToEigen(
        tf_buffer_.lookupTransform(detections->sensor_frame, fixed_frame_, detections->header.stamp));
    have_transform = true;
  }
  catch (const tf2::TransformException& e)
  {
    ROS_WARN_THROTTLE(10.0, "tracker: no transform %s -> %s, so no predicted boxes for unseen people: %s",
                      fixed_frame_.c_str(), detections->sensor_frame.c_str(), e.what());
  }
  TrackArray::Ptr results(new TrackArray);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    SensorStatus& sensor = sensors_[detections->sensor_frame];
    sensor.last_arrival = ros::WallTime::now();
    ++sensor.frames;
    const long resets_before = tracker_.statistics().resets;
    tracker_.processFrame(stamp, detections->sensor_frame, trackerDetectionsFromMsg(*detections));
    if (tracker_.statistics().resets != resets_before)
      trails_.clear();  // the core reset itself (time went backwards); the trails follow
    *results = tracksAfterFrame(tracker_.tracks(), *detections, have_transform ? &sensor_from_fixed : nullptr,
                                predicted_box_timeout_);
    trails_.update(*results);
    if (markers_pub_.getNumSubscribers() > 0)
      markers_pub_.publish(makeTrackMarkers(*results, trails_));
  }
  results_pub_.publish(results);
  if (image_pub_.getNumSubscribers() > 0)
    publishImage(*results, *detections);
}

void TrackerRos::publishImage(const TrackArray& tracks, const DetectionArray& detections)
{
  sensor_msgs::ImageConstPtr image;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& candidate : recent_images_)
      if (candidate->header.frame_id == detections.sensor_frame &&
          std::abs((candidate->header.stamp - detections.header.stamp).toSec()) < 0.02)
        image = candidate;
  }
  if (!image)
    return;  // the image shown is one camera's; other sensors' frames have none here
  cv_bridge::CvImagePtr canvas;
  try
  {
    canvas = cv_bridge::toCvCopy(image, sensor_msgs::image_encodings::BGR8);
  }
  catch (const cv_bridge::Exception& e)
  {
    ROS_WARN_THROTTLE(5.0, "tracker: cannot draw on the image (%s): %s", image->encoding.c_str(), e.what());
    return;
  }
  drawTracks(canvas->image, tracks, detections.sensor_frame);
  image_pub_.publish(canvas->toImageMsg());
}
}  // namespace rgbd_people_tracking
