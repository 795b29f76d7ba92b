// One frame's work, called by the nodelets live and by `track_bag` offline, so the two run the
// same code frame for frame:
//   voxelize        a sensor cloud -> its voxel grid (offline; live, the voxel_filter nodelet)
//   FrameAssembler  cloud + the RGB image nearest its stamp (within max_image_delay) + camera_info
//   detectFrame     one assembled frame + ground plane + tf -> DetectionArray in the fixed frame
//   trackFrame      one DetectionArray -> the tracker's TrackArray after it (with boxes)
//   tracksFileRows  the rows of the evaluator's tracks file for one TrackArray
// The wrappers add the transport (subscriptions, tf listener, locks, throttled logs); track_bag
// adds the bag reading.
#pragma once

#include <deque>
#include <optional>
#include <string>
#include <tf2/buffer_core.h>
#include <vector>

#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>

#include "rgbd_people_tracking/DetectionArray.h"
#include "rgbd_people_tracking/TrackArray.h"
#include "rgbd_people_tracking/detection/people_detector.h"
#include "rgbd_people_tracking/detection/voxel_filter.h"
#include "rgbd_people_tracking/ros/message_conversions.h"
#include "rgbd_people_tracking/ros/cloud_types.h"
#include "rgbd_people_tracking/tracking/tracker.h"

namespace rgbd_people_tracking
{
// A cloud with its image and the sensor's camera_info, ready for detectFrame.
struct AssembledFrame
{
  RosCloudConstPtr cloud;
  sensor_msgs::ImageConstPtr image;
  sensor_msgs::CameraInfoConstPtr camera_info;
};

// The pairing rule of one sensor: a cloud goes with the image whose stamp is nearest its own among
// those within max_image_delay s that have arrived (the last kImageCache images); a cloud without
// such an image (or before any camera_info) waits for it, up to kWaitingClouds clouds, and is
// dropped once an image later than its stamp + max_image_delay arrives (none can pair any more).
// Not thread-safe: the live wrapper holds its lock around the calls.
class FrameAssembler
{
public:
  static constexpr size_t kImageCache = 10;
  static constexpr size_t kWaitingClouds = 5;

  explicit FrameAssembler(double max_image_delay) : max_image_delay_(max_image_delay) {}

  // Each returns the frames complete now, oldest first.
  std::vector<AssembledFrame> addCloud(const RosCloudConstPtr& cloud);
  std::vector<AssembledFrame> addImage(const sensor_msgs::ImageConstPtr& image);
  std::vector<AssembledFrame> setCameraInfo(const sensor_msgs::CameraInfoConstPtr& info);

  bool hasCameraInfo() const { return bool(camera_info_); }
  double maxImageDelay() const { return max_image_delay_; }
  // Clouds given up because no image within max_image_delay came (since the previous call).
  size_t takeDroppedClouds();

private:
  sensor_msgs::ImageConstPtr imageFor(const RosCloudConstPtr& cloud) const;
  std::vector<AssembledFrame> pairWaiting();

  double max_image_delay_;
  sensor_msgs::CameraInfoConstPtr camera_info_;
  std::deque<sensor_msgs::ImageConstPtr> images_;
  std::deque<RosCloudConstPtr> waiting_;
  size_t dropped_ = 0;
};

// Why a frame gave no DetectionArray, or what was wrong with it: `kind` names the warning for
// per-kind throttling, `message` is the sentence to log.
struct FrameProblem
{
  std::string kind;
  std::string message;
};

struct DetectedFrame
{
  DetectionArray::Ptr detections;  // null when the frame was skipped (see problem)
  std::optional<FrameProblem> problem;
  DetectionTimings timings;
};

// The voxel grid of a sensor cloud, with the cloud's header (what the voxel_filter nodelet publishes).
RosCloudPtr voxelize(const VoxelFilter& filter, const sensor_msgs::PointCloud2& cloud);

// The floor z = 0 of `base_frame` in the sensor frame at `stamp` (throws tf2::TransformException).
GroundPlane groundFromTf(const tf2::BufferCore& tf, const std::string& sensor_frame, const std::string& base_frame,
                         const ros::Time& stamp);

// Runs the detector on one frame: checks the image against camera_info, converts it to BGR, looks
// up fixed_frame <- the cloud's frame at the cloud's stamp and builds the DetectionArray. A
// detector report other than ok still gives an (empty) array, with the report as the problem.
// A fixed frame whose z axis is more than `max_fixed_frame_tilt_deg` from the floor's up direction
// (e.g. the camera's optical frame) has no floor in it: the frame is skipped with the problem
// kind "fixed_frame_not_level" (detections there would lie on the image plane, not the floor).
DetectedFrame detectFrame(const PeopleDetector& detector, const AssembledFrame& frame, const GroundPlane& ground,
                          const tf2::BufferCore& tf, const std::string& fixed_frame, double max_fixed_frame_tilt_deg);

struct TrackedFrame
{
  bool processed = false;  // false: the tracker dropped or held the frame (no output for it)
  bool reset = false;      // the tracker reset itself on this frame (time went backwards)
  TrackArray::Ptr tracks;  // set when processed
  std::optional<FrameProblem> problem;
};

// Feeds one DetectionArray to the tracker. Predicted boxes of tracks unseen in this frame use the
// sensor's pose from tf at the array's stamp (none when tf lacks it: then `problem` says so).
// `receive_time`: the clock time the array arrived (NaN offline). `boxes_shown`: the caller's state
// for the boxes of people hidden behind others (tracksAfterFrame), kept from frame to frame.
TrackedFrame trackFrame(Tracker& tracker, const DetectionArray& detections, const tf2::BufferCore& tf,
                        double predicted_box_timeout, double receive_time, BoxesShown& boxes_shown);

// The tracks file (architecture.md, "Files the harness exchanges"; read and written by
// harness/mot_files.py, filled from TrackArray messages by harness/evaluate.tracks_from_messages):
//   frame,id,bb_left,bb_top,bb_width,bb_height,confidence,x,y,z
// one row per track that is confirmed (not NEW) and has a non-empty box in the frame. Numbers are
// written as Python's repr() writes a float (shortest round-trip form, "12.0", "1e-05"), the
// confidence as its float32 value's shortest form, so this and write_mot_file give the same bytes.
struct TracksFileRow
{
  size_t frame;
  uint32_t id;
  std::string line;  // with its newline
};
std::vector<TracksFileRow> tracksFileRows(const TrackArray& tracks, size_t frame);

// `value` as Python's repr(float) writes it.
std::string pythonFloatRepr(double value);
}  // namespace rgbd_people_tracking
