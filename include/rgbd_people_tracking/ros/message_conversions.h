// Conversions between the ROS-free cores' types and this package's messages. Shared by the
// nodelets and by the offline `track_bag` tool, so both run exactly the same code.
#pragma once

#include <Eigen/Geometry>
#include <geometry_msgs/PoseArray.h>
#include <map>
#include <sensor_msgs/CameraInfo.h>
#include <set>
#include <std_msgs/Header.h>
#include <string>
#include <vector>

#include "rgbd_people_tracking/DetectionArray.h"
#include "rgbd_people_tracking/GroundPlaneStamped.h"
#include "rgbd_people_tracking/Track.h"
#include "rgbd_people_tracking/TrackArray.h"
#include "rgbd_people_tracking/detection/types.h"
#include "rgbd_people_tracking/tracking/types.h"

namespace rgbd_people_tracking
{
CameraIntrinsics intrinsicsFromCameraInfo(const sensor_msgs::CameraInfo& info);

GroundPlane groundPlaneFromMsg(const GroundPlaneStamped& msg);

// The floor z = 0 of `base_frame`, expressed in the sensor frame (sensor_from_base maps base
// coordinates to sensor coordinates).
GroundPlane groundPlaneFromTransform(const Eigen::Isometry3d& sensor_from_base);

// One sensor frame's people in the fixed frame. `sensor_header` is the cloud's header (sensor
// frame, stamp); `fixed_from_sensor` the tf transform at that stamp.
DetectionArray makeDetectionArray(const std::vector<PersonDetection>& people, const std_msgs::Header& sensor_header,
                                  const std::string& fixed_frame, const Eigen::Isometry3d& fixed_from_sensor,
                                  const CameraIntrinsics& intrinsics, const GroundPlane& ground);

// The tracker core's view of a DetectionArray (floor positions in the array's fixed frame).
std::vector<TrackerDetection> trackerDetectionsFromMsg(const DetectionArray& array);

Track trackToMsg(const TrackOutput& track);
TrackArray trackArrayToMsg(const std::vector<TrackOutput>& tracks, const std_msgs::Header& header);

// Below this speed (m/s) a person's walking direction is noise: the pose keeps the identity orientation.
constexpr double kMinSpeedForHeading = 0.1;

// The confirmed (not NEW) tracks as poses for consumers that do not read our messages (planners,
// costmap layers, rviz's PoseArray display): floor position, yaw along the velocity, in the
// order of `tracks` and with its header.
geometry_msgs::PoseArray confirmedTrackPoses(const TrackArray& tracks);

// The image box of a person `height` tall standing at `floor_position` (fixed frame), in a camera at
// `sensor_from_fixed`, as wide as a person seen whole (kSeenWholeWidthToHeight of its height); empty
// when the person is behind the camera or outside the image.
ImageBox projectPersonBox(const Eigen::Vector2d& floor_position, double height,
                          const Eigen::Isometry3d& sensor_from_fixed, const CameraIntrinsics& intrinsics);

// A confirmed track unseen for longer than predicted_box_timeout keeps its predicted box while a
// person seen in the same frame stands in front of it (nearer to the sensor by more than a body's
// depth, kOccluderMinDepthGap) and covers at least kHiddenShare of that box: a person more than
// half hidden behind another is not expected to be detected, and is still there. Only while the
// chain is unbroken, though: the track had a box in every frame of that sensor since it was last
// detected (BoxesShown). A person who walked out of the depth range or the image, with nobody in
// front, loses the box after the timeout and does not get it back when someone later passes in
// front of where they are predicted. Nor does a track seen (from its start to its last detection)
// for less than predicted_box_timeout: it would be shown unseen for longer than it was ever seen,
// and such a track is rarely a person who went behind someone. In the tuning scenes, of the boxes
// this rule drew for tracks with no more than their confirming detections, none was a person (95
// false positives: duplicate tracks in a crowd that people then walked in front of). Nor does a
// person predicted farther than kHiddenMaxDepth: a Kinect's depth noise grows with the square of
// the distance (about 0.1 m at 8 m), so the walking speed estimated there carries the box off the
// person within a second.
constexpr double kOccluderMinDepthGap = 0.3;  // m
constexpr double kHiddenShare = 0.5;
constexpr double kHiddenMaxDepth = 8.0;  // m, along the optical axis

// Per sensor frame, the ids of the tracks that had a box (detected or predicted) in its last frame.
using BoxesShown = std::map<std::string, std::set<uint32_t>>;

// The tracks as published after one sensor frame: a track has a box in that sensor's image only,
// its associated detection's box, or else (confirmed tracks unseen for at most
// `predicted_box_timeout` s, or hidden behind a person seen in this frame as above, when
// `sensor_from_fixed` is known) the box its predicted position projects to (box_predicted).
// `shown` carries the chain from frame to frame (updated here); without it, no hidden person keeps
// a box past the timeout.
TrackArray tracksAfterFrame(const std::vector<TrackOutput>& tracks, const DetectionArray& frame,
                            const Eigen::Isometry3d* sensor_from_fixed, double predicted_box_timeout,
                            BoxesShown* shown = nullptr);
}  // namespace rgbd_people_tracking
