#include "rgbd_people_tracking/ros/frame_pipeline.h"

#include <algorithm>
#include <boost/make_shared.hpp>
#include <charconv>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cv_bridge/cv_bridge.h>
#include <pcl_conversions/pcl_conversions.h>
#include <tf2/exceptions.h>
#include <tf2_eigen/tf2_eigen.h>

#include "rgbd_people_tracking/ros/message_conversions.h"

namespace rgbd_people_tracking
{
namespace
{
ros::Time stampOf(const RosCloudConstPtr& cloud)
{
  return pcl_conversions::fromPCL(cloud->header.stamp);
}

std::string format(const char* pattern, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* pattern, ...)
{
  char text[1024];
  va_list args;
  va_start(args, pattern);
  std::vsnprintf(text, sizeof(text), pattern, args);
  va_end(args);
  return text;
}
}  // namespace

sensor_msgs::ImageConstPtr FrameAssembler::imageFor(const RosCloudConstPtr& cloud) const
{
  const ros::Time stamp = stampOf(cloud);
  sensor_msgs::ImageConstPtr image;
  double best = max_image_delay_;
  for (const sensor_msgs::ImageConstPtr& candidate : images_)
  {
    const double dt = std::abs((candidate->header.stamp - stamp).toSec());
    if (dt <= best)
    {
      best = dt;
      image = candidate;
    }
  }
  return image;
}

std::vector<AssembledFrame> FrameAssembler::pairWaiting()
{
  std::vector<AssembledFrame> ready;
  if (!camera_info_)
    return ready;
  const ros::Time newest_image = images_.empty() ? ros::Time() : images_.back()->header.stamp;
  for (auto it = waiting_.begin(); it != waiting_.end();)
  {
    if (const sensor_msgs::ImageConstPtr image = imageFor(*it))
    {
      ready.push_back({*it, image, camera_info_});
      it = waiting_.erase(it);
    }
    else if (!images_.empty() && (newest_image - stampOf(*it)).toSec() > max_image_delay_)
    {
      ++dropped_;
      it = waiting_.erase(it);
    }
    else
      ++it;
  }
  return ready;
}

std::vector<AssembledFrame> FrameAssembler::addCloud(const RosCloudConstPtr& cloud)
{
  waiting_.push_back(cloud);
  while (waiting_.size() > kWaitingClouds)
  {
    waiting_.pop_front();
    ++dropped_;
  }
  return pairWaiting();
}

std::vector<AssembledFrame> FrameAssembler::addImage(const sensor_msgs::ImageConstPtr& image)
{
  images_.push_back(image);
  while (images_.size() > kImageCache)
    images_.pop_front();
  return pairWaiting();
}

std::vector<AssembledFrame> FrameAssembler::setCameraInfo(const sensor_msgs::CameraInfoConstPtr& info)
{
  camera_info_ = info;
  return pairWaiting();
}

size_t FrameAssembler::takeDroppedClouds()
{
  const size_t dropped = dropped_;
  dropped_ = 0;
  return dropped;
}

RosCloudPtr voxelize(const VoxelFilter& filter, const sensor_msgs::PointCloud2& cloud)
{
  Cloud converted;
  pcl::fromROSMsg(cloud, converted);
  RosCloudPtr voxels(new Cloud);
  filter.filter(converted, *voxels);
  voxels->header = pcl_conversions::toPCL(cloud.header);
  return voxels;
}

GroundPlane groundFromTf(const tf2::BufferCore& tf, const std::string& sensor_frame, const std::string& base_frame,
                         const ros::Time& stamp)
{
  return groundPlaneFromTransform(tf2::transformToEigen(tf.lookupTransform(sensor_frame, base_frame, stamp)));
}

DetectedFrame detectFrame(const PeopleDetector& detector, const AssembledFrame& frame, const GroundPlane& ground,
                          const tf2::BufferCore& tf, const std::string& fixed_frame, double max_fixed_frame_tilt_deg)
{
  DetectedFrame result;
  const Cloud& cloud = *frame.cloud;
  const sensor_msgs::Image& image = *frame.image;
  const sensor_msgs::CameraInfo& info = *frame.camera_info;
  const ros::Time stamp = stampOf(frame.cloud);
  if (image.width != info.width || image.height != info.height)
  {
    result.problem = FrameProblem{"image_size", format("image %ux%u disagrees with camera_info %ux%u; skipping",
                                                       image.width, image.height, info.width, info.height)};
    return result;
  }
  if (info.K[0] <= 0.0 || info.K[4] <= 0.0)
  {
    result.problem = FrameProblem{"no_focal_length", "camera_info has no focal length; skipping"};
    return result;
  }
  cv_bridge::CvImageConstPtr bgr;
  try
  {
    bgr = cv_bridge::toCvShare(frame.image, sensor_msgs::image_encodings::BGR8);
  }
  catch (const cv_bridge::Exception& e)
  {
    result.problem = FrameProblem{
        "image_encoding", format("cannot convert the image (%s) to bgr8: %s", image.encoding.c_str(), e.what())};
    return result;
  }
  Eigen::Isometry3d fixed_from_sensor;
  try
  {
    fixed_from_sensor = tf2::transformToEigen(tf.lookupTransform(fixed_frame, cloud.header.frame_id, stamp));
  }
  catch (const tf2::TransformException& e)
  {
    result.problem = FrameProblem{"no_transform", e.what()};
    return result;
  }
  const Eigen::Vector3d up_in_fixed = fixed_from_sensor.linear() * ground.upNormal().cast<double>();
  const double tilt_deg = std::acos(std::clamp(up_in_fixed.z(), -1.0, 1.0)) * 180.0 / M_PI;
  if (tilt_deg > max_fixed_frame_tilt_deg)
  {
    result.problem = FrameProblem{
        "fixed_frame_not_level",
        format("the fixed frame '%s' has no floor in it: its z axis is %.0f deg from the floor's up direction (more "
               "than %.0f), so detections and tracks would not stand on the floor; publishing none. For a camera on a "
               "tripod use tracking.launch fixed_camera:=true (a floor frame from the ground plane); otherwise set "
               "fixed_frame to a frame with z up on the floor (odom, map)",
               fixed_frame.c_str(), tilt_deg, max_fixed_frame_tilt_deg)};
    return result;
  }
  const CameraIntrinsics intrinsics = intrinsicsFromCameraInfo(info);
  DetectionReport report;
  const std::vector<PersonDetection> people =
      detector.detect(cloud, bgr->image, intrinsics, ground, &result.timings, &report);
  if (report.status != DetectionStatus::kOk)
    result.problem = FrameProblem{"no_detection", format("no detection in the cloud (frame '%s'): %s",
                                                         cloud.header.frame_id.c_str(), report.reason.c_str())};
  std_msgs::Header header;
  header.stamp = stamp;
  header.frame_id = cloud.header.frame_id;
  result.detections = boost::make_shared<DetectionArray>(
      makeDetectionArray(people, header, fixed_frame, fixed_from_sensor, intrinsics, ground));
  return result;
}

TrackedFrame trackFrame(Tracker& tracker, const DetectionArray& detections, const tf2::BufferCore& tf,
                        double predicted_box_timeout, double receive_time, BoxesShown& boxes_shown)
{
  TrackedFrame result;
  Eigen::Isometry3d sensor_from_fixed;  // for the boxes of people this sensor should see but did not detect
  bool have_transform = false;
  try
  {
    sensor_from_fixed = tf2::transformToEigen(
        tf.lookupTransform(detections.sensor_frame, detections.header.frame_id, detections.header.stamp));
    have_transform = true;
  }
  catch (const tf2::TransformException& e)
  {
    result.problem = FrameProblem{
        "no_transform", format("no transform %s -> %s, so no predicted boxes for unseen "
                               "people: %s",
                               detections.header.frame_id.c_str(), detections.sensor_frame.c_str(), e.what())};
  }
  const long resets_before = tracker.statistics().resets;
  const long processed_before = tracker.statistics().frames_processed;
  tracker.processFrame(detections.header.stamp.toSec(), detections.sensor_frame, trackerDetectionsFromMsg(detections),
                       receive_time);
  result.reset = tracker.statistics().resets != resets_before;
  if (result.reset)
    boxes_shown.clear();  // a reset tracker starts its ids again
  // A frame dropped or held for its stamp gets no output: results stamped 1 s back or days ahead
  // would look like a clock jump to consumers (the follower stops on one).
  result.processed = tracker.statistics().frames_processed != processed_before;
  if (result.processed)
    result.tracks = boost::make_shared<TrackArray>(tracksAfterFrame(tracker.tracks(), detections,
                                                                    have_transform ? &sensor_from_fixed : nullptr,
                                                                    predicted_box_timeout, &boxes_shown));
  return result;
}

std::string pythonFloatRepr(double value)
{
  if (std::isnan(value))
    return "nan";
  if (std::isinf(value))
    return value > 0 ? "inf" : "-inf";
  // The shortest round-trip digits (as Python finds them), then Python's layout: positional
  // notation when the decimal exponent is in [-4, 16), with ".0" on whole numbers, else d.ddde+XX.
  char text[64];
  const std::to_chars_result scientific =
      std::to_chars(text, text + sizeof(text), value, std::chars_format::scientific);
  const std::string s(text, scientific.ptr);
  const bool negative = s[0] == '-';
  const size_t e = s.find('e');
  std::string digits;
  for (size_t i = negative ? 1 : 0; i < e; ++i)
    if (s[i] != '.')
      digits += s[i];
  const int exponent = std::atoi(s.c_str() + e + 1);
  const int point = exponent + 1;  // digits before the decimal point
  std::string out = negative ? "-" : "";
  if (exponent >= -4 && exponent < 16)
  {
    if (point <= 0)
      out += "0." + std::string(static_cast<size_t>(-point), '0') + digits;
    else if (static_cast<size_t>(point) >= digits.size())
      out += digits + std::string(static_cast<size_t>(point) - digits.size(), '0') + ".0";
    else
      out += digits.substr(0, static_cast<size_t>(point)) + "." + digits.substr(static_cast<size_t>(point));
  }
  else
  {
    out += digits.substr(0, 1);
    if (digits.size() > 1)
      out += "." + digits.substr(1);
    char exponent_text[16];
    std::snprintf(exponent_text, sizeof(exponent_text), "e%c%02d", exponent < 0 ? '-' : '+', std::abs(exponent));
    out += exponent_text;
  }
  return out;
}

namespace
{
// A float32 message field as the decimal it stands for (harness/evaluate.py, _shortest_float32).
double shortestFloat32(float value)
{
  char text[32];
  const std::to_chars_result shortest = std::to_chars(text, text + sizeof(text), value);
  *shortest.ptr = '\0';
  return std::strtod(text, nullptr);
}
}  // namespace

std::vector<TracksFileRow> tracksFileRows(const TrackArray& tracks, size_t frame)
{
  std::vector<TracksFileRow> rows;
  for (const Track& track : tracks.tracks)
  {
    if (!track.has_box || track.box.width == 0 || track.box.height == 0 || track.state == Track::NEW)
      continue;
    std::string line = std::to_string(frame) + "," + std::to_string(track.id);
    for (const double value :
         {double(track.box.x_offset), double(track.box.y_offset), double(track.box.width), double(track.box.height),
          shortestFloat32(track.confidence), track.position.x, track.position.y, track.position.z})
      line += "," + pythonFloatRepr(value);
    rows.push_back({frame, track.id, line + "\n"});
  }
  return rows;
}
}  // namespace rgbd_people_tracking
