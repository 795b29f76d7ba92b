// The floor plane from a cloud alone (no person needed), or from three clicked points.
#pragma once

#include <string>

#include "rgbd_people_tracking/detection/types.h"

namespace rgbd_people_tracking
{
struct GroundPlaneEstimatorParams
{
  // Prior: the sensor's up direction in its own frame (optical frame: -y) and its height.
  Eigen::Vector3f up_prior = Eigen::Vector3f(0.0f, -1.0f, 0.0f);
  float max_tilt_deg = 30.0f;      // planes tilted more than this from the prior are not the floor
  float height_prior = -1.0f;      // sensor height above the floor (m); < 0: unknown
  float max_height_error = 0.5f;   // when height_prior >= 0, planes farther than this from it are rejected
  float min_sensor_height = 0.1f;  // the floor is at least this far below the sensor (m)
  float inlier_distance = 0.02f;   // RANSAC inlier band (m)
  int iterations = 300;
  int max_points = 20000;  // the cloud is subsampled evenly to at most this many points
  float max_depth = 6.0f;  // farther points are too noisy for the fit (Kinect: 5 cm at 6 m)
  unsigned seed = 42;
};

// RANSAC for the plane with most support among those whose normal is within max_tilt_deg of
// up_prior and that lie below the sensor; a plane with many points under it (a table top, a seat)
// loses against the floor beneath. The winner is refined by least squares on its inliers.
class GroundPlaneEstimator
{
public:
  explicit GroundPlaneEstimator(const GroundPlaneEstimatorParams& params = GroundPlaneEstimatorParams());

  // false when no plane fits the priors; `inliers` (optional) gets the supporting point count.
  // The plane comes out oriented up: d > 0, so a*x + b*y + c*z + d is the height above the floor.
  bool estimate(const Cloud& cloud, GroundPlane& plane, int* inliers = nullptr) const;

  // The plane through three floor points (e.g. clicked in the image), oriented up. false when the
  // points are (nearly) collinear, not finite, or the plane passes through the sensor.
  static bool fromThreePoints(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
                              GroundPlane& plane);

private:
  GroundPlaneEstimatorParams params_;
};

// Least-squares plane through `points` (smallest principal axis), oriented up (d > 0).
// false with fewer than 3 points or a degenerate spread.
bool fitPlaneLeastSquares(const std::vector<Eigen::Vector3f>& points, GroundPlane& plane);

// Ground plane files: yaml with `ground_plane: [a, b, c, d]` and `frame_id: ...`.
// Errors (missing file, malformed content) fill `error` with a message naming the file.
// save writes through writeFileAtomically (common/atomic_file.h): a failure never leaves a
// half-written or clobbered file, a symbolic link at `path` or at the temporary's name is never
// followed; an invalid plane is refused before anything is written.
bool loadGroundPlaneYaml(const std::string& path, GroundPlane& plane, std::string* frame_id, std::string* error);
bool saveGroundPlaneYaml(const std::string& path, const GroundPlane& plane, const std::string& frame_id,
                         std::string* error);
}  // namespace rgbd_people_tracking
