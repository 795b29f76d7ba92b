// Loading organized clouds from .pcd files, and making lower-resolution versions of them.
#pragma once

#include <string>

#include "rgbd_people_tracking/detection/types.h"

namespace rgbd_people_tracking
{
// Reads an XYZRGB(A) .pcd file. Throws std::runtime_error naming the file when it is missing,
// unreadable or not a point cloud.
Cloud::Ptr loadPcdFile(const std::string& path);

// Every factor-th pixel of every factor-th row of an organized cloud (QVGA from VGA with 2):
// what a sensor at the lower resolution would see, without smoothing.
Cloud subsampleOrganized(const Cloud& organized, int factor);

// The intrinsics of subsampleOrganized's result: pixel (u, v) there is (factor*u, factor*v) here.
CameraIntrinsics subsampledIntrinsics(const CameraIntrinsics& intrinsics, int factor);

// The Kinect v1 RGB intrinsics (fx = fy = 525 at 640x480) scaled to a width x height image
// (480x640 and its scalings: the sensor turned to portrait).
CameraIntrinsics kinectIntrinsics(int width, int height);

// Counts of a cloud's points: finite ones, and whether any has a colour other than black.
struct CloudSummary
{
  std::size_t finite = 0;
  bool has_colour = false;
};
CloudSummary summarize(const Cloud& cloud);
}  // namespace rgbd_people_tracking
