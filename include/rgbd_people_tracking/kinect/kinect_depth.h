// Kinect v1 depth conversions, ROS- and libfreenect-free.
//
// The Kinect reports depth either registered to the RGB camera in millimetres (libfreenect's
// FREENECT_DEPTH_REGISTERED, 0 = no reading) or as an 11-bit raw disparity (FREENECT_DEPTH_11BIT,
// the only depth mode of Debian's fakenect 0.5.3). The raw value is an inverse depth,
// z = 8 * baseline * focal / (offset - raw) (Konolige and Mihelich's model of the Kinect: the
// disparity in 1/8 pixel measured against a reference plane), 2047 = no reading.
#pragma once

#include <cstddef>
#include <cstdint>

namespace rgbd_people_tracking
{
struct DisparityModel
{
  double baseline = 0.075;  // m, IR projector to IR camera
  double focal = 580.0;     // px, IR camera at 640x480
  double offset = 1090.0;   // raw value of a point at infinity

  static constexpr std::uint16_t kNoReading = 2047;

  // Depth in metres of `raw`, or 0 when it is no reading (2047, or at or beyond infinity).
  double depthMetres(std::uint16_t raw) const;
  // The raw value whose depth is nearest to `depth_metres`; kNoReading for no depth (<= 0 or not finite)
  // or one the 11 bits cannot hold.
  std::uint16_t rawDisparity(double depth_metres) const;
};

// Raw disparities -> depth in millimetres (0 = no reading), `count` values; the two may not overlap.
void disparityToMillimetres(const std::uint16_t* raw, std::size_t count, const DisparityModel& model,
                            std::uint16_t* millimetres);
}  // namespace rgbd_people_tracking
