#include "rgbd_people_tracking/detection/ground_plane_estimator.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <random>
#include <sstream>
#include <stdexcept>

#include "rgbd_people_tracking/common/atomic_file.h"
#include "rgbd_people_tracking/detection/yaml_file.h"

namespace rgbd_people_tracking
{
namespace
{
constexpr float kPi = 3.14159265358979f;

// Oriented so that the sensor (the origin) is on the positive side: d > 0.
GroundPlane orientedUp(const Eigen::Vector3f& normal, float d)
{
  Eigen::Vector4f c(normal.x(), normal.y(), normal.z(), d);
  if (d < 0.0f)
    c = -c;
  return GroundPlane(c);
}

struct Hypothesis
{
  Eigen::Vector3f normal;  // unit, towards up_prior
  float d = 0.0f;          // sensor height
};

bool setError(std::string* error, const std::string& message)
{
  if (error)
    *error = message;
  return false;
}
}  // namespace

GroundPlaneEstimator::GroundPlaneEstimator(const GroundPlaneEstimatorParams& params) : params_(params) {}

bool fitPlaneLeastSquares(const std::vector<Eigen::Vector3f>& points, GroundPlane& plane)
{
  if (points.size() < 3)
    return false;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points)
    mean += p.cast<double>();
  mean /= double(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points)
  {
    const Eigen::Vector3d q = p.cast<double>() - mean;
    cov += q * q.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
  if (solver.info() != Eigen::Success)
    return false;
  // The two largest spreads must be real: a line or a blob is not a plane.
  if (!(solver.eigenvalues()(1) > 1e-9 * std::max(1.0, solver.eigenvalues()(2))))
    return false;
  const Eigen::Vector3d n = solver.eigenvectors().col(0).normalized();
  plane = orientedUp(n.cast<float>(), static_cast<float>(-n.dot(mean)));
  return plane.valid();
}

bool GroundPlaneEstimator::estimate(const Cloud& cloud, GroundPlane& plane, int* inliers) const
{
  if (inliers)
    *inliers = 0;
  const Eigen::Vector3f up = params_.up_prior.normalized();
  if (!up.allFinite())
    return false;
  const float cos_max_tilt = std::cos(params_.max_tilt_deg * kPi / 180.0f);

  // Finite points within the useful depth, evenly subsampled.
  std::size_t finite = 0;
  for (const auto& p : cloud.points)
    if (std::isfinite(p.x) && std::isfinite(p.y) && p.z > 0.0f && p.z <= params_.max_depth)
      ++finite;
  if (finite < 3)
    return false;
  const std::size_t stride =
      std::max<std::size_t>(1, (finite + params_.max_points - 1) / std::max(1, params_.max_points));
  std::vector<Eigen::Vector3f> points;
  points.reserve(finite / stride + 1);
  std::size_t k = 0;
  for (const auto& p : cloud.points)
  {
    if (!(std::isfinite(p.x) && std::isfinite(p.y) && p.z > 0.0f && p.z <= params_.max_depth))
      continue;
    if (k++ % stride == 0)
      points.emplace_back(p.x, p.y, p.z);
  }
  if (points.size() < 3)
    return false;

  auto acceptable = [&](const Eigen::Vector3f& n, float d)
  {
    if (n.dot(up) < cos_max_tilt)
      return false;
    if (d < params_.min_sensor_height)
      return false;
    if (params_.height_prior >= 0.0f && std::fabs(d - params_.height_prior) > params_.max_height_error)
      return false;
    return true;
  };
  const float band = params_.inlier_distance;
  // A floor has (almost) nothing under it; a table top has the floor under it.
  const float below_margin = std::max(3.0f * band, 0.08f);
  auto score = [&](const Eigen::Vector3f& n, float d, int* support)
  {
    int in = 0, below = 0;
    for (const auto& p : points)
    {
      const float h = n.dot(p) + d;
      if (std::fabs(h) <= band)
        ++in;
      else if (h < -below_margin)
        ++below;
    }
    if (support)
      *support = in;
    return in - 2 * below;
  };

  std::mt19937 rng(params_.seed);
  std::uniform_int_distribution<std::size_t> pick(0, points.size() - 1);
  bool found = false;
  Hypothesis best;
  int best_score = 0;
  for (int it = 0; it < params_.iterations; ++it)
  {
    const Eigen::Vector3f& a = points[pick(rng)];
    const Eigen::Vector3f& b = points[pick(rng)];
    const Eigen::Vector3f& c = points[pick(rng)];
    Eigen::Vector3f n = (b - a).cross(c - a);
    const float norm = n.norm();
    if (!(norm > 1e-6f))
      continue;
    n /= norm;
    if (n.dot(up) < 0.0f)
      n = -n;
    const float d = -n.dot(a);
    if (!acceptable(n, d))
      continue;
    const int s = score(n, d, nullptr);
    if (!found || s > best_score)
    {
      found = true;
      best_score = s;
      best.normal = n;
      best.d = d;
    }
  }
  if (!found)
    return false;

  // Least-squares refinement on the inliers, twice (the second with the refined band).
  Hypothesis refined = best;
  std::vector<Eigen::Vector3f> support_points;
  for (int pass = 0; pass < 2; ++pass)
  {
    support_points.clear();
    for (const auto& p : points)
      if (std::fabs(refined.normal.dot(p) + refined.d) <= band)
        support_points.push_back(p);
    GroundPlane fitted;
    if (!fitPlaneLeastSquares(support_points, fitted))
      break;
    const float n_norm = fitted.coefficients.head<3>().norm();
    const Eigen::Vector3f n = fitted.coefficients.head<3>() / n_norm;
    const float d = fitted.coefficients[3] / n_norm;
    if (!acceptable(n, d))
      break;
    refined.normal = n;
    refined.d = d;
  }
  int support = 0;
  score(refined.normal, refined.d, &support);
  if (support < 3)
    return false;
  plane = GroundPlane(Eigen::Vector4f(refined.normal.x(), refined.normal.y(), refined.normal.z(), refined.d));
  if (inliers)
    *inliers = support;
  return true;
}

bool GroundPlaneEstimator::fromThreePoints(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
                                           GroundPlane& plane)
{
  if (!a.allFinite() || !b.allFinite() || !c.allFinite())
    return false;
  const Eigen::Vector3f n = (b - a).cross(c - a);
  const float scale = std::max({(b - a).squaredNorm(), (c - a).squaredNorm(), (c - b).squaredNorm()});
  // Collinear points: the cross product is tiny compared with the triangle's sides.
  if (!(n.norm() > 1e-3f * scale))
    return false;
  const Eigen::Vector3f unit = n.normalized();
  const float d = -unit.dot(a);
  if (std::fabs(d) < 1e-3f)
    return false;  // through the sensor: not a floor under it
  plane = orientedUp(unit, d);
  return true;
}

bool loadGroundPlaneYaml(const std::string& path, GroundPlane& plane, std::string* frame_id, std::string* error)
{
  try
  {
    const YamlFile yaml = YamlFile::read(path);
    const std::vector<double> values = yaml.numbers("ground_plane");
    if (values.size() != 4)
      return setError(error, path + " line " + std::to_string(yaml.line("ground_plane")) +
                                 ": ground_plane needs 4 numbers [a, b, c, d], got " + std::to_string(values.size()));
    const GroundPlane loaded{Eigen::Vector4f(float(values[0]), float(values[1]), float(values[2]), float(values[3]))};
    if (!loaded.valid())
      return setError(error, path + ": ground_plane [a, b, c, d] has a zero or non-finite normal (a, b, c)");
    plane = loaded;
    if (frame_id)
      *frame_id = yaml.has("frame_id") ? yaml.text("frame_id") : std::string();
    return true;
  }
  catch (const std::exception& e)
  {
    return setError(error, std::string("ground plane file: ") + e.what());
  }
}

bool saveGroundPlaneYaml(const std::string& path, const GroundPlane& plane, const std::string& frame_id,
                         std::string* error)
{
  if (!plane.valid())
    return setError(error, "refusing to write " + path + ": the ground plane has a zero or non-finite normal");
  if (frame_id.find_first_of("\n\r\"") != std::string::npos)
    return setError(error, "refusing to write " + path + ": frame_id contains a newline or quote");
  std::ostringstream text;
  text << "# Ground plane a*x + b*y + c*z + d = 0 in frame_id (the RGB optical frame), metres.\n";
  text << std::setprecision(9) << "ground_plane: [" << plane.coefficients[0] << ", " << plane.coefficients[1] << ", "
       << plane.coefficients[2] << ", " << plane.coefficients[3] << "]\n";
  text << "frame_id: \"" << frame_id << "\"\n";

  return writeFileAtomically(path, text.str(), error);
}
}  // namespace rgbd_people_tracking
