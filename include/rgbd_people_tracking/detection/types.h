// Plain data types of the ROS-free detection core.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <vector>

#include "rgbd_people_tracking/common/image_box.h"

namespace rgbd_people_tracking
{
using PointT = pcl::PointXYZRGB;
using Cloud = pcl::PointCloud<PointT>;

// Pinhole intrinsics of the RGB camera that detection boxes refer to.
struct CameraIntrinsics
{
  double fx = 525.0, fy = 525.0, cx = 319.5, cy = 239.5;
  int width = 640, height = 480;

  // Intrinsics of the same camera at another resolution (e.g. QVGA from VGA).
  CameraIntrinsics scaledTo(int new_width, int new_height) const
  {
    CameraIntrinsics s = *this;
    const double sx = double(new_width) / width, sy = double(new_height) / height;
    s.fx *= sx;
    s.cx = (cx + 0.5) * sx - 0.5;
    s.fy *= sy;
    s.cy = (cy + 0.5) * sy - 0.5;
    s.width = new_width;
    s.height = new_height;
    return s;
  }
};

// The floor, a*x + b*y + c*z + d = 0, in the sensor's frame.
struct GroundPlane
{
  Eigen::Vector4f coefficients = Eigen::Vector4f::Zero();

  GroundPlane() = default;
  explicit GroundPlane(const Eigen::Vector4f& c) : coefficients(c) {}

  bool valid() const { return coefficients.allFinite() && coefficients.head<3>().norm() > 1e-6f; }

  // Signed height above the floor, positive on the sensor's side whatever sign the coefficients
  // carry (the sensor is always above the floor).
  float heightAbove(const Eigen::Vector3f& p) const
  {
    const float n = coefficients.head<3>().norm();
    const float sign = coefficients[3] > 0.0f ? 1.0f : -1.0f;  // value at the sensor origin is d
    return sign * (coefficients.head<3>().dot(p) + coefficients[3]) / n;
  }

  // Height of the sensor (the origin) above the floor.
  float sensorHeight() const { return std::fabs(coefficients[3]) / coefficients.head<3>().norm(); }

  // Unit normal pointing up (from the floor towards the sensor).
  Eigen::Vector3f upNormal() const
  {
    const float sign = coefficients[3] > 0.0f ? 1.0f : -1.0f;
    return sign * coefficients.head<3>().normalized();
  }
};

// One validated (or, when asked, rejected) person candidate, in the sensor frame.
struct PersonDetection
{
  // PCL's person geometry: the centre of the head's points projected onto the floor is `bottom`,
  // `top` is `height` above it, `centroid` half way between (the person's centre).
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  Eigen::Vector3f top = Eigen::Vector3f::Zero();     // head top: `height` above `bottom`
  Eigen::Vector3f bottom = Eigen::Vector3f::Zero();  // floor point under the person
  float height = 0.0f;                               // highest point above the floor (m)
  float distance = 0.0f;                             // sensor to centroid (m)
  ImageBox box;             // the person (top to bottom, half as wide) in the RGB image, clipped to it
  float confidence = 0.0f;  // the classifier's own score (scales differ between classifiers)
  float evidence = 0.0f;    // classifier-independent: personEvidence() of the confidence
  bool fully_visible = true;
  // Cut by the image's top border (the head above the view): found by the truncated-person check
  // (truncated_person_check.h), `height` and `top` are the visible top, `confidence` is the check's
  // shape score (0..1), not a classifier's.
  bool truncated = false;
  int histogram_bins_per_channel = 0;
  std::vector<float> color_histogram;  // bins^3, sums to 1 (RGB order)
  int num_points = 0;
};

// Wall-clock time of each stage of one detect() call, milliseconds. voxel_ms is detectOrganized's
// voxel filter (with the RGB image taken from the cloud's colours in the same pass); total_ms
// covers the whole call.
struct DetectionTimings
{
  double voxel_ms = 0, ground_ms = 0, clustering_ms = 0, subclustering_ms = 0, hog_ms = 0, total_ms = 0;
};
}  // namespace rgbd_people_tracking
