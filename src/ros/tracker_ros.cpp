#include "rgbd_people_tracking/ros/tracker_ros.h"

#include <cmath>
#include <ctime>
#include <iomanip>
#include <limits>
#include <sstream>
#include <cv_bridge/cv_bridge.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include "rgbd_people_tracking/ros/frame_pipeline.h"
#include "rgbd_people_tracking/ros/message_conversions.h"
#include "rgbd_people_tracking/ros/parameters.h"

namespace rgbd_people_tracking
{
namespace
{
constexpr size_t kImageCacheSize = 10;
constexpr double kWarningPeriod = 5.0;  // s between two warnings of one kind (resets: every one)

// The core's warnings, throttled per kind (and per tracker, each owning its `throttle`), so that
// one kind cannot hide another; a reset is always told.
Tracker::WarningHandler throttledWarnings(LogThrottle& throttle)
{
  return [&throttle](TrackerWarning kind, const std::string& warning)
  {
    const char* name = trackerWarningName(kind);
    throttle.warn(name, kind == TrackerWarning::Reset ? 0.0 : kWarningPeriod, "tracker (%s): %s", name,
                  warning.c_str());
  };
}

constexpr double kRestartWarningSeconds = 10.0;  // the tracker's own status stays WARN this long after a restart

std::string wallClockText(const ros::WallTime& time)
{
  const std::time_t seconds = static_cast<std::time_t>(time.sec);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char text[32];
  std::strftime(text, sizeof(text), "%H:%M:%S UTC", &utc);
  return text;
}

// ros::param::set waits for the master as long as it is down, which would stall the tracker with
// it; this fails at once instead (the caller writes again later).
bool setParamWithoutWaiting(const ros::NodeHandle& nh, const std::string& key, const XmlRpc::XmlRpcValue& value)
{
  XmlRpc::XmlRpcValue request, result, payload;
  request[0] = ros::this_node::getName();
  request[1] = nh.resolveName(key);
  request[2] = value;
  return ros::master::execute("setParam", request, result, payload, false);
}
}  // namespace

TrackerRos::TrackerRos(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : nh_(nh),
      private_nh_(private_nh),
      tf_listener_(tf_buffer_),
      input_guard_(private_nh.getNamespace(), kDefaultMaxCloudPoints, loadMaxImagePixels(ParamReader(private_nh)),
                   loadInputTimeout(ParamReader(private_nh))),
      tracker_(TrackerParams())
{
  const TrackerNodeParams loaded = loadTrackerNodeParams(ParamReader(private_nh_));
  tracker_.setParams(loaded);
  fixed_frame_ = loaded.fixed_frame;
  trails_ = TrackTrails(static_cast<size_t>(loaded.trail_length));
  const std::string image_topic = loaded.image_topic;  // deprecated: remap `image`
  sensor_timeout_ = loaded.sensor_timeout;
  predicted_box_timeout_ = loaded.predicted_box_timeout;

  tracker_.setWarningHandler(throttledWarnings(throttle_));

  reconfigure_ = std::make_unique<ReconfigureForwarder<TrackerConfig, TrackerNodeParams>>(
      private_nh_, trackerParamTable(), loaded,
      [this](const TrackerNodeParams& requested, const TrackerNodeParams& previous)
      { return reconfigure(requested, previous); },
      "tracker");

  started_ = ros::WallTime::now();
  restoreAfterRestart();

  // Relative names: outputs in the node's namespace (/tracker/results for a node named tracker),
  // inputs `detections` and `image` remapped by launch/tracker.launch.
  results_pub_ = private_nh_.advertise<TrackArray>("results", 10);
  poses_pub_ = private_nh_.advertise<geometry_msgs::PoseArray>("poses", 10);
  markers_pub_ = private_nh_.advertise<visualization_msgs::MarkerArray>("markers", 10);
  image_pub_ = private_nh_.advertise<sensor_msgs::Image>("image", 2);
  if (!image_topic.empty())
  {
    if (image_topic != "image")
      ROS_WARN("tracker: ~image_topic is deprecated; remap `image` to %s instead", image_topic.c_str());
    image_sub_ = nh_.subscribe(image_topic, 5, &TrackerRos::imageCallback, this);
    input_guard_.watch(image_sub_.getTopic(), "sensor_msgs/Image");
  }
  detections_sub_ = nh_.subscribe("detections", 20, &TrackerRos::detectionsCallback, this);
  input_guard_.watch(detections_sub_.getTopic(), "rgbd_people_tracking/DetectionArray");
  diagnostics_pub_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
  diagnostics_timer_ = nh_.createWallTimer(ros::WallDuration(1.0), &TrackerRos::publishDiagnostics, this);
}

void TrackerRos::restoreAfterRestart()
{
  int next_track_id = 0;
  if (!private_nh_.getParam("restart_state/next_track_id", next_track_id))
  {
    saveRestartState(tracker_.nextTrackId(), nullptr, nullptr);  // so that a respawned tracker knows it is one
    return;
  }
  int live_tracks = 0;
  double alive_at = 0.0;
  std::vector<std::string> sensors;
  private_nh_.getParam("restart_state/live_tracks", live_tracks);
  private_nh_.getParam("restart_state/alive_at", alive_at);
  private_nh_.getParam("restart_state/sensors", sensors);
  tracker_.setNextTrackId(next_track_id);
  saved_next_track_id_ = tracker_.nextTrackId();
  saved_live_tracks_ = 0;
  setParamWithoutWaiting(private_nh_, "restart_state/live_tracks", 0);
  std::ostringstream report;
  report << "restarted at " << wallClockText(started_);
  if (alive_at > 0.0 && started_.toSec() >= alive_at)
    report << " after an outage of about " << std::fixed << std::setprecision(1) << started_.toSec() - alive_at << " s";
  report << ": " << live_tracks << " tracks from before are gone, ids continue from " << saved_next_track_id_;
  restart_report_ = report.str();
  ROS_WARN("tracker %s", restart_report_.c_str());
  for (const std::string& sensor : sensors)
    sensors_[sensor].last_arrival = started_;  // listed as waiting until its detections come again
}

void TrackerRos::saveRestartState(int next_track_id, const size_t* live_tracks, const std::vector<std::string>* sensors)
{
  std::lock_guard<std::mutex> lock(restart_state_mutex_);
  // Callbacks may finish out of order: never write an older id. A failed write is tried again next frame.
  if (next_track_id > saved_next_track_id_ &&
      setParamWithoutWaiting(private_nh_, "restart_state/next_track_id", next_track_id))
    saved_next_track_id_ = next_track_id;
  if (live_tracks && *live_tracks != saved_live_tracks_ &&
      setParamWithoutWaiting(private_nh_, "restart_state/live_tracks", static_cast<int>(*live_tracks)))
    saved_live_tracks_ = *live_tracks;
  if (sensors)
  {
    XmlRpc::XmlRpcValue names;
    names.setSize(static_cast<int>(sensors->size()));
    for (size_t i = 0; i < sensors->size(); ++i)
      names[static_cast<int>(i)] = (*sensors)[i];
    setParamWithoutWaiting(private_nh_, "restart_state/sensors", names);
  }
}

void TrackerRos::checkMaster(diagnostic_msgs::DiagnosticStatus& self)
{
  if (!ros::master::check())
  {
    self.level = diagnostic_msgs::DiagnosticStatus::ERROR;
    self.message = "the ROS master " + ros::master::getURI() + " is unreachable";
    throttle_.error("no_master", 10.0, "tracker: %s; connections made before go on, nothing new can connect",
                    self.message.c_str());
    return;
  }
  std::string run_id;
  if (!ros::param::get("/run_id", run_id) || run_id == master_run_id_)
  {
    if (!master_restart_report_.empty())
    {
      self.level = diagnostic_msgs::DiagnosticStatus::ERROR;
      self.message = master_restart_report_;
    }
    return;
  }
  if (!master_run_id_.empty())
  {
    master_restart_report_ = "the ROS master " + ros::master::getURI() +
                             " was restarted: the nodes started before it are not registered with it, so new "
                             "subscribers (rviz, rostopic, a respawned stage) cannot reach them; connections made "
                             "before go on. Restart the launch to register the graph again";
    ROS_ERROR("tracker: %s", master_restart_report_.c_str());
    self.level = diagnostic_msgs::DiagnosticStatus::ERROR;
    self.message = master_restart_report_;
    std::lock_guard<std::mutex> lock(restart_state_mutex_);
    saved_next_track_id_ = 0;  // the new master has no restart state: write it again on the next frame
    saved_live_tracks_ = std::numeric_limits<size_t>::max();
  }
  master_run_id_ = run_id;
}

void TrackerRos::publishDiagnostics(const ros::WallTimerEvent&)
{
  diagnostic_msgs::DiagnosticArray array;
  array.header.stamp = ros::Time::now();
  const ros::WallTime now = ros::WallTime::now();
  setParamWithoutWaiting(private_nh_, "restart_state/alive_at",
                         now.toSec());  // a successor tells from it how long the outage was

  diagnostic_msgs::DiagnosticStatus self;
  self.name = "rgbd_people_tracking: tracker";
  self.hardware_id = private_nh_.getNamespace();
  const bool just_restarted = !restart_report_.empty() && (now - started_).toSec() < kRestartWarningSeconds;
  self.level = just_restarted ? diagnostic_msgs::DiagnosticStatus::WARN : diagnostic_msgs::DiagnosticStatus::OK;
  self.message = restart_report_.empty() ? "running since " + wallClockText(started_) : restart_report_;
  checkMaster(self);
  diagnostic_msgs::KeyValue next_id;
  next_id.key = "next track id";
  std::unique_lock<std::mutex> lock(mutex_);
  const int next_track_id = tracker_.nextTrackId();
  const size_t live_tracks = live_tracks_;
  next_id.value = std::to_string(next_track_id);
  self.values.push_back(next_id);
  array.status.push_back(self);
  for (auto& [frame, status] : sensors_)
  {
    diagnostic_msgs::DiagnosticStatus s;
    s.name = "rgbd_people_tracking: detections from " + frame;
    s.hardware_id = frame;
    const double silent = (now - status.last_arrival).toSec();
    if (status.frames == 0)
    {
      s.level = diagnostic_msgs::DiagnosticStatus::WARN;
      s.message = "waiting for detections since the tracker restarted";
    }
    else if (silent > sensor_timeout_)
    {
      s.level = diagnostic_msgs::DiagnosticStatus::STALE;
      s.message = "no detections for " + std::to_string(static_cast<int>(silent)) + " s";
      throttle_.warn("stale_sensor " + frame, 10.0, "tracker: sensor '%s' has sent no detections for %.1f s",
                     frame.c_str(), silent);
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
  array.status.push_back(input_guard_.diagnostics());
  for (diagnostic_msgs::DiagnosticStatus& input : input_guard_.checkInputs())
    array.status.push_back(std::move(input));
  lock.unlock();
  diagnostics_pub_.publish(array);
  saveRestartState(next_track_id, &live_tracks, nullptr);  // the count of tracks a crash would lose, once a second
}

TrackerNodeParams TrackerRos::reconfigure(const TrackerNodeParams& requested, const TrackerNodeParams& previous)
{
  const std::string problem = trackerProblem(requested);
  if (!problem.empty())
  {
    ROS_ERROR("tracker: %s; keeping the previous values", problem.c_str());
    return previous;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  tracker_.setParams(requested);
  return requested;
}

void TrackerRos::imageCallback(const ros::MessageEvent<const sensor_msgs::Image>& event)
{
  input_guard_.received(image_sub_.getTopic());
  if (!input_guard_.accept(*event.getConstMessage(), image_sub_.getTopic(), event.getPublisherName()))
    return;
  std::lock_guard<std::mutex> lock(mutex_);
  recent_images_.push_back(event.getConstMessage());
  while (recent_images_.size() > kImageCacheSize)
    recent_images_.pop_front();
}

// The boxes of people a sensor should see but did not detect need sensor <- fixed frame at the
// detections' stamp. On a busy machine that transform can arrive just after the detections (offline
// it is always there), and the boxes, so the tracks rows, would then differ from an offline run. So
// a sensor whose frames have had the transform waits for it a little (wall time, never on a
// stopped simulated clock); one that never had it pays nothing and gets the "no_transform" warning.
bool TrackerRos::waitForTransform(const DetectionArray& detections)
{
  constexpr double kTransformWait = 0.1;  // wall s
  const std::string& sensor = detections.sensor_frame;
  bool had_transform = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto known = sensors_.find(sensor);
    had_transform = known != sensors_.end() && known->second.had_transform;
  }
  const auto available = [&]
  { return tf_buffer_.canTransform(sensor, detections.header.frame_id, detections.header.stamp); };
  bool found = available();
  const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(kTransformWait);
  while (!found && had_transform && ros::WallTime::now() < until)
  {
    ros::WallDuration(0.002).sleep();
    found = available();
  }
  return found;
}

void TrackerRos::detectionsCallback(const DetectionArray::ConstPtr& detections)
{
  ROS_DEBUG_NAMED("zero_copy", "tracker: receive detections %p stamp %lu", static_cast<const void*>(detections.get()),
                  static_cast<unsigned long>(detections->header.stamp.toNSec()));
  input_guard_.received(detections_sub_.getTopic());
  if (detections->header.frame_id != fixed_frame_)
  {
    throttle_.warn("wrong_frame", 5.0,
                   "tracker: detections from '%s' are in frame '%s', not the fixed frame '%s'; "
                   "ignoring them",
                   detections->sensor_frame.c_str(), detections->header.frame_id.c_str(), fixed_frame_.c_str());
    return;
  }
  const bool have_transform = waitForTransform(*detections);
  TrackedFrame tracked;
  int next_track_id = 0;
  std::unique_ptr<std::vector<std::string>> sensor_names;  // set when a new sensor appears
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!sensors_.count(detections->sensor_frame))
    {
      sensor_names = std::make_unique<std::vector<std::string>>();
      for (const auto& known : sensors_)
        sensor_names->push_back(known.first);
      sensor_names->push_back(detections->sensor_frame);
    }
    SensorStatus& sensor = sensors_[detections->sensor_frame];
    sensor.had_transform = sensor.had_transform || have_transform;
    sensor.last_arrival = ros::WallTime::now();
    ++sensor.frames;
    const ros::Time now = ros::Time::now();  // zero while a simulated clock has not started
    tracked = trackFrame(tracker_, *detections, tf_buffer_, predicted_box_timeout_,
                         now.isZero() ? std::numeric_limits<double>::quiet_NaN() : now.toSec(), boxes_shown_);
    if (tracked.reset)
      trails_.clear();  // the core reset itself (time went backwards); the trails follow
    if (tracked.processed)
    {
      trails_.update(*tracked.tracks);
      if (markers_pub_.getNumSubscribers() > 0)
        markers_pub_.publish(makeTrackMarkers(*tracked.tracks, trails_));
      next_track_id = tracker_.nextTrackId();
      live_tracks_ = tracked.tracks->tracks.size();
    }
  }
  if (tracked.problem)
    throttle_.warn(tracked.problem->kind, 10.0, "tracker: %s", tracked.problem->message.c_str());
  if (!tracked.processed)
    return;
  // Before the ids reach anyone; only a new id or sensor costs a call to the master.
  saveRestartState(next_track_id, nullptr, sensor_names.get());
  results_pub_.publish(tracked.tracks);
  poses_pub_.publish(confirmedTrackPoses(*tracked.tracks));
  if (image_pub_.getNumSubscribers() > 0)
    publishImage(*tracked.tracks, *detections);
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
    throttle_.warn("image_encoding", 5.0, "tracker: cannot draw on the image (%s): %s", image->encoding.c_str(),
                   e.what());
    return;
  }
  drawTracks(canvas->image, tracks, detections.sensor_frame);
  image_pub_.publish(canvas->toImageMsg());
}
}  // namespace rgbd_people_tracking
