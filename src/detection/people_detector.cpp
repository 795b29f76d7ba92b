#include "rgbd_people_tracking/detection/people_detector.h"

#include <algorithm>
#include <limits>
#include <optional>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "rgbd_people_tracking/detection/euclidean_clustering.h"
#include "rgbd_people_tracking/detection/ground_plane_estimator.h"
#include "rgbd_people_tracking/detection/head_based_subclustering.h"
#include "rgbd_people_tracking/detection/hog_classifier.h"
#include "rgbd_people_tracking/detection/truncated_person_check.h"

namespace rgbd_people_tracking
{
namespace
{
using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start)
{
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

constexpr float kPi = 3.14159265358979f;
// The floor strip checked in front of a legless cluster's foot point: along the line of sight,
// from kStripNear to kStripFar closer to the sensor than the foot point (a person's own feet
// reach about 0.15 m), kStripHalfWidth to each side; this many floor voxels seen there mean the
// legs' place is in view.
constexpr float kStripNear = 0.2f, kStripFar = 0.6f, kStripHalfWidth = 0.15f;
constexpr int kSeenFloorPoints = 4;
constexpr float kMinSensorHeight = 0.05f;  // a "floor" through the sensor is no floor

bool isBlack(const cv::Mat& bgr)
{
  for (int r = 0; r < bgr.rows; ++r)
  {
    const unsigned char* p = bgr.ptr<unsigned char>(r);
    const int n = bgr.cols * bgr.channels();
    for (int i = 0; i < n; ++i)
      if (p[i])
        return false;
  }
  return true;
}

bool project(const CameraIntrinsics& k, const Eigen::Vector3f& p, Eigen::Vector2f& px)
{
  if (!(p.z() > 1e-3f))
    return false;
  px = Eigen::Vector2f(float(k.fx * p.x() / p.z() + k.cx), float(k.fy * p.y() / p.z() + k.cy));
  return px.allFinite();
}

// `p` projected into the upright image (turned by `rotation`, as the HOG window is cut).
bool projectUpright(const CameraIntrinsics& k, ImageRotation rotation, const Eigen::Vector3f& p, Eigen::Vector2f& px)
{
  if (!project(k, p, px))
    return false;
  px = rotatePixel(px, rotation, k.width, k.height);
  return true;
}

float angleDeg(const Eigen::Vector3f& a, const Eigen::Vector3f& b)
{
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0f, 1.0f)) * 180.0f / kPi;
}

std::string sizeText(int w, int h)
{
  return std::to_string(w) + "x" + std::to_string(h);
}

// True when the cluster shows legs: its points near the floor span a leg's width across the view
// (a pole's do not).
bool showsLegs(const PersonCluster& cluster, const std::vector<FloorPoint>& points)
{
  const float distance = cluster.floor_position.norm();  // the sensor stands at floor (0, 0)
  if (!(distance > 0.0f))
    return true;
  const Eigen::Vector2f across(-cluster.floor_position.y() / distance, cluster.floor_position.x() / distance);
  return legsWidthAcross(points, cluster.indices, across) >= kMinLegsWidth;
}

// True when the floor just in front of a cluster's foot point is in view (floor voxels seen in the
// strip there).
bool floorInFrontInView(const PersonCluster& cluster, const std::vector<Eigen::Vector3f>& floor_points,
                        const GroundFrame& frame)
{
  const float distance = cluster.floor_position.norm();
  if (!(distance > kStripFar))
    return false;
  const Eigen::Vector2f along = cluster.floor_position / distance;
  const Eigen::Vector2f across(-along.y(), along.x());
  const float centre_across = across.dot(cluster.floor_position);
  int seen = 0;
  for (const Eigen::Vector3f& p : floor_points)
  {
    const Eigen::Vector2f q = frame.floorOf(p);
    const float a = distance - along.dot(q);
    if (a >= kStripNear && a <= kStripFar && std::fabs(across.dot(q) - centre_across) <= kStripHalfWidth)
      ++seen;
  }
  return seen >= kSeenFloorPoints;
}

std::vector<float> colourHistogram(const Cloud& voxels, const std::vector<int>& voxel_of_point,
                                   const std::vector<int>& indices, int bins, const cv::Mat& bgr,
                                   const CameraIntrinsics& intrinsics)
{
  std::vector<float> hist(std::size_t(bins) * bins * bins, 0.0f);
  auto add = [&](int r, int g, int b) {
    hist[std::size_t((r * bins) >> 8) * bins * bins + std::size_t((g * bins) >> 8) * bins + ((b * bins) >> 8)] += 1.0f;
  };
  bool coloured = false;
  for (int i : indices)
  {
    const PointT& p = voxels.points[voxel_of_point[i]];
    if (p.r || p.g || p.b)
    {
      coloured = true;
      break;
    }
  }
  float total = 0.0f;
  for (int i : indices)
  {
    const PointT& p = voxels.points[voxel_of_point[i]];
    if (coloured)
    {
      add(p.r, p.g, p.b);
      total += 1.0f;
      continue;
    }
    // A cloud without colour: look the points up in the image instead.
    Eigen::Vector2f px;
    if (!project(intrinsics, p.getVector3fMap(), px))
      continue;
    const int u = int(std::lround(px.x())), v = int(std::lround(px.y()));
    if (u < 0 || v < 0 || u >= bgr.cols || v >= bgr.rows)
      continue;
    const cv::Vec3b c = bgr.at<cv::Vec3b>(v, u);
    add(c[2], c[1], c[0]);
    total += 1.0f;
  }
  if (total > 0.0f)
    for (float& h : hist)
      h /= total;
  return hist;
}

// A truncated person as a detection: on the floor where the check put its trunk's axis, its
// visible top as `top` and `height`, its box from the image's top row down to its floor point (or
// the image's bottom), as wide as its points project.
PersonDetection truncatedDetection(const TruncatedPerson& person, const std::vector<FloorPoint>& points,
                                   const GroundFrame& frame, const CameraIntrinsics& intrinsics, float voxel_size)
{
  PersonDetection d;
  d.truncated = true;
  d.fully_visible = false;
  d.bottom = frame.lateral * person.floor_position.x() + frame.forward * person.floor_position.y() -
             frame.up * frame.sensor_height;
  d.top = d.bottom + frame.up * person.top_height;
  d.centroid = 0.5f * (d.top + d.bottom);
  d.height = person.top_height;
  d.distance = d.centroid.norm();
  d.confidence = person.score;
  d.evidence = truncatedPersonEvidence(person.score);
  d.num_points = int(person.indices.size());
  float left = std::numeric_limits<float>::max(), right = std::numeric_limits<float>::lowest();
  float lowest_row = std::numeric_limits<float>::lowest();
  for (int i : person.indices)
  {
    Eigen::Vector2f px;
    const Eigen::Vector3f& q = points[i].position;
    if (!project(intrinsics, q, px))
      continue;
    const float half_voxel_px = 0.5f * voxel_size * float(intrinsics.fx) / q.z();
    left = std::min(left, px.x() - half_voxel_px);
    right = std::max(right, px.x() + half_voxel_px);
    lowest_row = std::max(lowest_row, px.y() + half_voxel_px);
  }
  Eigen::Vector2f feet_px;
  const float bottom_row = project(intrinsics, d.bottom, feet_px) ? std::max(feet_px.y(), lowest_row) : lowest_row;
  const cv::Rect box =
      cv::Rect(int(std::lround(left)), 0, int(std::lround(right - left)), int(std::lround(bottom_row))) &
      cv::Rect(0, 0, intrinsics.width, intrinsics.height);
  d.box.x = box.x;
  d.box.y = box.y;
  d.box.width = box.width;
  d.box.height = box.height;
  return d;
}

// The truncated people (truncated_person_check.h) among the clusters cut by the image's top border,
// those without evidence left out unless `keep_rejected`; `taken` marks their points.
std::vector<TruncatedPerson> findTruncatedPeople(const std::vector<FloorPoint>& points,
                                                 const std::vector<std::vector<int>>& clusters,
                                                 const CameraIntrinsics& intrinsics,
                                                 const TruncatedPersonParams& params, bool keep_rejected,
                                                 std::vector<char>& taken)
{
  std::vector<TruncatedPerson> people;
  for (const std::vector<int>& cluster : clusters)
    if (touchesTopBorder(points, cluster, intrinsics, params))
      for (TruncatedPersonVerdict& verdict : checkTruncatedPeople(points, cluster, intrinsics, params))
        if (verdict.person && (keep_rejected || truncatedPersonEvidence(verdict.found.score) > 0.0f))
          people.push_back(std::move(verdict.found));
  for (const TruncatedPerson& person : people)
    for (int i : person.indices)
      taken[i] = 1;
  return people;
}
// The stages of PeopleDetector::detect, in the order it runs them.

// Why the inputs cannot be used ("" when they can), with the status to report.
std::pair<DetectionStatus, std::string> inputProblem(const Cloud& voxels, const cv::Mat& bgr,
                                                     const CameraIntrinsics& intrinsics, const GroundPlane& ground,
                                                     const PeopleDetectorParams& params)
{
  if (!ground.valid())
    return {DetectionStatus::kInvalidGround, "the ground plane has a zero or non-finite normal"};
  if (ground.sensorHeight() < kMinSensorHeight)
    return {DetectionStatus::kInvalidGround, "the ground plane passes through the sensor"};
  if (!(intrinsics.fx > 0 && intrinsics.fy > 0 && std::isfinite(intrinsics.cx) && std::isfinite(intrinsics.cy) &&
        std::isfinite(intrinsics.fx) && std::isfinite(intrinsics.fy) && intrinsics.width > 0 && intrinsics.height > 0))
    return {DetectionStatus::kInvalidIntrinsics, "the camera intrinsics are not valid (fx, fy, size must be > 0)"};
  if (bgr.empty() || bgr.type() != CV_8UC3)
    return {DetectionStatus::kImageMismatch, "the RGB image is missing or not 8-bit, 3-channel"};
  if (bgr.cols != intrinsics.width || bgr.rows != intrinsics.height)
    return {DetectionStatus::kImageMismatch, "the image is " + sizeText(bgr.cols, bgr.rows) +
                                                 " but the camera info is for " +
                                                 sizeText(intrinsics.width, intrinsics.height)};
  if (!(params.voxel_size > 0 && params.cluster_tolerance > 0 && params.ground_threshold >= 0 &&
        params.histogram_bins_per_channel >= 1 && params.histogram_bins_per_channel <= 64))
    return {DetectionStatus::kInvalidParameters,
            "voxel_size and cluster_tolerance must be > 0, histogram_bins_per_channel in 1..64"};
  if (voxels.empty())
    return {DetectionStatus::kEmptyCloud, "the cloud is empty"};
  if (isBlack(bgr))
    return {DetectionStatus::kNoColour, "the RGB image is all black (a cloud without colour?)"};
  return {DetectionStatus::kOk, ""};
}

// Ground removal: points within the band are floor, points under it are noise or reflections.
struct GroundSplit
{
  Eigen::Vector3f up;   // the floor's unit normal, towards the sensor
  float offset = 0.0f;  // the sensor's height above the given plane
  std::vector<Eigen::Vector3f> floor_points;
  std::vector<int> kept;  // indices (in the voxels) of the points above the band
  int finite = 0;
};

GroundSplit splitAtGround(const Cloud& voxels, const GroundPlane& ground, float ground_threshold)
{
  GroundSplit split;
  const Eigen::Vector3f normal = ground.coefficients.head<3>();
  const float inv_norm = 1.0f / normal.norm();
  const float sign = ground.coefficients[3] > 0.0f ? 1.0f : -1.0f;
  split.up = sign * normal * inv_norm;
  split.offset = sign * ground.coefficients[3] * inv_norm;
  split.kept.reserve(voxels.size());
  for (std::size_t i = 0; i < voxels.size(); ++i)
  {
    const PointT& p = voxels.points[i];
    if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)))
      continue;
    ++split.finite;
    const Eigen::Vector3f q(p.x, p.y, p.z);
    const float h = split.up.dot(q) + split.offset;
    if (std::fabs(h) <= ground_threshold)
      split.floor_points.push_back(q);
    else if (h > 0.0f)
      split.kept.push_back(int(i));
  }
  return split;
}

// PCL refits the plane to the floor points when there are enough of them (300 at 6 cm voxels); a
// refit too far from the given plane is refused.
GroundPlane refinedGround(const GroundPlane& ground, const GroundSplit& split, const PeopleDetectorParams& params)
{
  if (!params.refine_ground || float(split.floor_points.size()) < 300.0f * 0.06f / params.voxel_size)
    return ground;
  GroundPlane refit;
  if (!fitPlaneLeastSquares(split.floor_points, refit))
    return ground;
  const float refit_height = refit.coefficients[3] / refit.coefficients.head<3>().norm();
  if (angleDeg(refit.upNormal(), split.up) <= params.max_ground_change_deg &&
      std::fabs(refit_height - split.offset) <= params.max_ground_change_m)
    return refit;
  return ground;
}

// The points above the floor with their height and floor position in the ground frame.
std::vector<FloorPoint> pointsAboveFloor(const Cloud& voxels, const std::vector<int>& kept, const GroundFrame& frame)
{
  std::vector<FloorPoint> points(kept.size());
  for (std::size_t k = 0; k < kept.size(); ++k)
  {
    const PointT& p = voxels.points[kept[k]];
    points[k].position = Eigen::Vector3f(p.x, p.y, p.z);
    points[k].height = frame.heightOf(points[k].position);
    points[k].floor = frame.floorOf(points[k].position);
  }
  return points;
}

// Portrait: turn the image so that the floor's up direction points to its top (only when that
// direction really is sideways in the image: upright images need no turn).
ImageRotation imageRotation(const PeopleDetectorParams& params, const Eigen::Vector3f& up)
{
  if (params.portrait && std::abs(up.x()) > std::abs(up.y()))
    return up.x() > 0.0f ? ImageRotation::kCounterClockwise90 : ImageRotation::kClockwise90;
  return ImageRotation::kNone;
}

// Something at least this much nearer to the camera than a cluster's nearest point hides what lies
// behind it in the image (a person's own arms or a bag reach about 0.3 m in front of the body).
constexpr float kNearerMargin = 0.3f;
// The lower part of a cluster counts as hidden when nearer points cover at least this share of
// where it would be (a person's width, from the cluster's lowest point down to its floor point).
constexpr float kMinHiddenShare = 0.5f;
// ... and when nearer points cover at most this share of it above that point: the obstacle hides
// the lower part only (a cabinet, a table). A nearer person or pole standing across the whole
// height hides a coat rack's missing legs just as well, and the coats above look like a person to
// HOG: only the legs (none) tell them apart, so such a cluster keeps its plain score.
constexpr float kMaxHiddenAbove = 0.1f;
// A cluster is scored as partly hidden at one side when nearer points cover this share of the
// person's width or more from that side (less is an arm or a bag in front of the body), and at
// most kMaxSideHidden (the rest is too little for HOG to tell a person).
constexpr float kMinSideHidden = 0.2f;
constexpr float kMaxSideHidden = 0.8f;
// ... and when at least this share of the classifier's blocks stays visible: fewer say too little
// (a third of the window's width, about half a person's).
constexpr double kMinVisibleBlockShare = 0.35;

// Where the image shows something clearly nearer than the cluster (each voxel covering its own
// footprint) in `region` of the upright image, as a mask of `size` pixels spread over that region
// (non-zero: hidden). Those pixels show an obstacle or another person in front, not this cluster.
// Empty when nothing nearer is there.
cv::Mat hiddenByNearerPoints(const PersonCluster& c, const std::vector<FloorPoint>& points, const ImageBox& region,
                             const cv::Size& size, const CameraIntrinsics& intrinsics, ImageRotation rotation,
                             float voxel_size)
{
  cv::Mat hidden;
  if (region.width <= 0 || region.height <= 0)
    return hidden;
  float nearest = std::numeric_limits<float>::max();
  for (int i : c.indices)
    nearest = std::min(nearest, points[i].position.z());
  const float hiding_depth = nearest - kNearerMargin;
  const float to_mask_x = float(size.width) / float(region.width);
  const float to_mask_y = float(size.height) / float(region.height);
  // Most nearer points lie beside the region: told apart without a division first. The upright
  // column times the depth is a * x + b * y + c * z, and a footprint is half_z / z pixels either
  // side; one pixel of margin leaves the exact test below to decide every point near an edge.
  const float fx = float(intrinsics.fx), fy = float(intrinsics.fy);
  const Eigen::Vector3f column_times_depth = [&]
  {
    switch (rotation)
    {
      case ImageRotation::kCounterClockwise90:  // the upright column is the image row
        return Eigen::Vector3f(0, fy, float(intrinsics.cy));
      case ImageRotation::kClockwise90:  // ... counted from the bottom
        return Eigen::Vector3f(0, -fy, float(intrinsics.height - 1 - intrinsics.cy));
      case ImageRotation::kNone:
        break;
    }
    return Eigen::Vector3f(fx, 0, float(intrinsics.cx));
  }();
  const float half_z = 0.5f * voxel_size * fx;
  const float left_edge = float(region.x) - 1.0f, right_edge = float(region.x + region.width) + 1.0f;
  for (const FloorPoint& p : points)
  {
    const float z = p.position.z();
    if (!(z < hiding_depth))
      continue;
    const float column_z = column_times_depth.dot(p.position);
    if (column_z + half_z < left_edge * z || column_z - half_z > right_edge * z)
      continue;
    Eigen::Vector2f upright;
    if (!projectUpright(intrinsics, rotation, p.position, upright))
      continue;
    const float half = half_z / z;  // the same float operations as 0.5 * voxel * fx / z
    const float left_x = (upright.x() - half - float(region.x)) * to_mask_x;
    const float right_x = (upright.x() + half - float(region.x)) * to_mask_x;
    const float top_y = (upright.y() - half - float(region.y)) * to_mask_y;
    const float bottom_y = (upright.y() + half - float(region.y)) * to_mask_y;
    // Most points fall beside the mask: skip them before rounding (floor and ceil are slow here).
    if (!(right_x > 0.0f && bottom_y > 0.0f && left_x < float(size.width) && top_y < float(size.height)))
      continue;
    const int left = int(std::floor(left_x)), right = int(std::ceil(right_x));
    const int top = int(std::floor(top_y)), bottom = int(std::ceil(bottom_y));
    const cv::Rect footprint = cv::Rect(left, top, right - left, bottom - top) & cv::Rect(cv::Point(), size);
    if (footprint.empty())
      continue;
    if (hidden.empty())
      hidden = cv::Mat::zeros(size, CV_8U);
    // Filled row by row: Mat::setTo costs more than the few bytes of one point's footprint.
    for (int row = footprint.y; row < footprint.y + footprint.height; ++row)
      std::fill_n(hidden.ptr<unsigned char>(row) + footprint.x, footprint.width, 255);
  }
  return hidden;
}

// True when something nearer covers most of where a cluster's legs would be (a person's width,
// from kLegsTop over the floor down to its floor point): a person standing behind another person
// or an obstacle, whose legs the camera cannot see, rather than coats on a rack in plain view.
bool legsPlaceHidden(const PersonCluster& c, const std::vector<FloorPoint>& points, const CameraIntrinsics& intrinsics,
                     ImageRotation rotation, float voxel_size)
{
  if (!(c.height > 0.0f))
    return false;
  const Eigen::Vector3f up = (c.top - c.bottom) / c.height;
  Eigen::Vector2f top, knee, bottom;
  if (!projectUpright(intrinsics, rotation, c.top, top) ||
      !projectUpright(intrinsics, rotation, c.bottom + up * kLegsTop, knee) ||
      !projectUpright(intrinsics, rotation, c.bottom, bottom))
    return false;
  const float width = kPersonWidthToHeight * (bottom.y() - top.y());
  ImageBox legs;
  legs.x = int(std::lround(bottom.x() - 0.5f * width));
  legs.y = int(std::lround(knee.y()));
  legs.width = int(std::lround(width));
  legs.height = int(std::lround(bottom.y() - knee.y()));
  const cv::Mat nearer = hiddenByNearerPoints(
      c, points, legs, cv::Size(std::max(legs.width, 1), std::max(legs.height, 1)), intrinsics, rotation, voxel_size);
  return !nearer.empty() && float(cv::countNonZero(nearer)) >= kMinHiddenShare * float(nearer.total());
}

// Head-based sub-clusters of a person's height and width, minus those the truncated-person check
// took and those that float: no legs, the floor just in front of them in view, and nothing nearer
// hiding where their legs would be (a person behind another person shows floor in front of the
// nearer one's feet, but not its own legs).
std::vector<PersonCluster> personCandidates(const std::vector<FloorPoint>& points,
                                            const std::vector<std::vector<int>>& clusters, const GroundFrame& frame,
                                            const std::vector<Eigen::Vector3f>& floor_points,
                                            const std::vector<char>& in_truncated, const CameraIntrinsics& intrinsics,
                                            ImageRotation rotation, const TruncatedPersonParams& truncated_params,
                                            const PeopleDetectorParams& params, DetectionReport& r)
{
  SubclusteringParams sub;
  sub.min_height = params.min_height;
  sub.max_height = params.max_height;
  sub.heads_minimum_distance = params.heads_minimum_distance;
  sub.bin_size = params.voxel_size;
  sub.min_points = params.min_cluster_points;
  std::vector<PersonCluster> candidates;
  for (PersonCluster& c : headBasedSubclustering(points, clusters, frame, sub))
  {
    const int taken =
        int(std::count_if(c.indices.begin(), c.indices.end(), [&](int i) { return in_truncated[i] != 0; }));
    if (2 * taken >= c.size() && touchesTopBorder(points, c.indices, intrinsics, truncated_params))
      continue;
    const bool tall_enough = c.height > params.min_height && c.height < params.max_height;
    const bool wide_enough = c.width() >= params.min_width && c.width() <= params.max_width;
    if (!tall_enough || !wide_enough)
      continue;
    if (params.reject_floating && !showsLegs(c, points) && floorInFrontInView(c, floor_points, frame) &&
        !legsPlaceHidden(c, points, intrinsics, rotation, params.voxel_size))
    {
      ++r.floating;
      continue;
    }
    candidates.push_back(std::move(c));
  }
  return candidates;
}

// How far a cluster's points reach across the upright image, each a voxel wide: [left, right) in
// pixels (left > right when none projects).
std::pair<float, float> clusterColumns(const PersonCluster& c, const std::vector<FloorPoint>& points,
                                       const CameraIntrinsics& intrinsics, ImageRotation rotation, float voxel_size)
{
  float left = std::numeric_limits<float>::max(), right = std::numeric_limits<float>::lowest();
  for (int index : c.indices)
  {
    const Eigen::Vector3f& q = points[index].position;
    Eigen::Vector2f q_r;
    if (!projectUpright(intrinsics, rotation, q, q_r))
      continue;
    const float half_voxel_px = 0.5f * voxel_size * float(intrinsics.fx) / q.z();
    left = std::min(left, q_r.x() - half_voxel_px);
    right = std::max(right, q_r.x() + half_voxel_px);
  }
  return {left, right};
}

// Which side of a candidate something nearer hides (hiddenBeside).
enum class HiddenSide
{
  kNone,
  kLeft,
  kRight
};

// The person box: head top to floor point, as wide as the cluster's points project (`columns`,
// clusterColumns), so it hugs the person the way a ground-truth box does (the HOG window, half as
// wide as tall, is the classifier's business); clipped to the image. Empty when nothing projects.
std::optional<cv::Rect> personBox(const Eigen::Vector2f& top_px, const Eigen::Vector2f& bottom_px,
                                  std::pair<float, float> columns, ImageRotation rotation, const cv::Mat& bgr,
                                  HiddenSide hidden_side, bool* inside)
{
  const Eigen::Vector2f top_r = rotatePixel(top_px, rotation, bgr.cols, bgr.rows);
  const Eigen::Vector2f bottom_r = rotatePixel(bottom_px, rotation, bgr.cols, bgr.rows);
  auto [left, right] = columns;
  if (!(right > left))
    return std::nullopt;
  // A person partly hidden or cut by the image edge projects narrower than a person is: then the
  // box takes a person's usual width (a quarter of the height) centred under the head.
  const float pixel_height = bottom_r.y() - top_r.y();
  const float usual_width = kPersonWidthToHeight * pixel_height;
  if (hidden_side != HiddenSide::kNone && right - left < usual_width)
  {
    // Behind something nearer at one side: the person goes on behind it from the edge in view.
    if (hidden_side == HiddenSide::kLeft)
      left = right - usual_width;
    else
      right = left + usual_width;
  }
  else if (right - left < 0.8f * usual_width)
  {
    const float head_x = 0.5f * (top_r.x() + bottom_r.x());
    left = head_x - 0.5f * usual_width;
    right = head_x + 0.5f * usual_width;
  }
  ImageBox upright;
  upright.height = int(std::lround(pixel_height));
  upright.width = int(std::lround(right - left));
  upright.x = int(std::lround(left));
  upright.y = int(std::lround(top_r.y()));
  const ImageBox full = unrotateBox(upright, rotation, bgr.cols, bgr.rows);
  const cv::Rect clipped = cv::Rect(full.x, full.y, full.width, full.height) & cv::Rect(0, 0, bgr.cols, bgr.rows);
  *inside = clipped.width == full.width && clipped.height == full.height;
  return clipped;
}

// Where the person is in the classifier's window: the middle 0.75 of its height (personWindow), a
// person's width (kPersonWidthToHeight of that height) centred across it.
cv::Rect personInWindow(const HogClassifier& classifier)
{
  const float height = float(classifier.windowHeight());
  const int width = std::max(1, int(std::lround(kPersonWidthToHeight * 0.75f * height)));
  return cv::Rect((classifier.windowWidth() - width) / 2, int(std::lround(0.125f * height)), width,
                  int(std::lround(0.75f * height)));
}

// The rows of the classifier's window (from the returned row down) that something nearer (`nearer`,
// hiddenByNearerPoints over the window) hides below a cluster that shows no legs: its lowest point
// well above the floor (higher than max_feet_height) and nearer points covering most of where its
// lower part would be, a person's width from that point down to its floor point, and hardly any of
// its part above. 0 otherwise: its legs are seen, nothing nearer is below it (a coat rack, a shelf
// standing alone), or what is nearer stands across its whole height (a person passing in front).
int hiddenFromWindowRow(const PersonCluster& c, const cv::Mat& nearer, const ImageBox& window,
                        const CameraIntrinsics& intrinsics, ImageRotation rotation, const HogClassifier& classifier,
                        const PeopleDetectorParams& params)
{
  if (!(c.lowest > params.max_feet_height) || !(c.height > 0.0f))
    return 0;
  const Eigen::Vector3f up = (c.top - c.bottom) / c.height;
  Eigen::Vector2f lowest_px, bottom_px;
  if (!projectUpright(intrinsics, rotation, c.bottom + up * c.lowest, lowest_px) ||
      !projectUpright(intrinsics, rotation, c.bottom, bottom_px))
    return 0;
  const float to_window = float(classifier.windowHeight()) / float(window.height);
  const float lowest_row = (lowest_px.y() - float(window.y)) * to_window;
  const float bottom_row = (bottom_px.y() - float(window.y)) * to_window;
  const cv::Rect person = personInWindow(classifier);
  const int first = int(std::lround(lowest_row));
  const cv::Rect lower_part = cv::Rect(person.x, first, person.width, int(std::lround(bottom_row)) - first) &
                              cv::Rect(0, 0, classifier.windowWidth(), classifier.windowHeight());
  if (nearer.empty() || lower_part.empty() ||
      float(cv::countNonZero(nearer(lower_part))) < kMinHiddenShare * float(lower_part.area()))
    return 0;
  const cv::Rect upper_part(lower_part.x, person.y, lower_part.width, std::max(0, lower_part.y - person.y));
  if (upper_part.empty() || float(cv::countNonZero(nearer(upper_part))) > kMaxHiddenAbove * float(upper_part.area()))
    return 0;
  return lower_part.y;
}

// The columns of the classifier's window that something nearer (`nearer`, as for
// hiddenFromWindowRow) hides beside a cluster whose points reach `columns` across the image
// (clusterColumns): nearer points cover most of the person's height there, in one run from the
// person's left or right edge up to the cluster's own points (a person half behind another, or
// stepping out from behind a cabinet). Those blocks show the occluder, not this cluster. Empty when
// no side is hidden, when what is nearer stands apart from the cluster (a slim person beside a
// cabinet: background between them), when less than kMinSideHidden of the person's width is hidden
// (an arm or a bag in front) or when too little of it is left to score.
cv::Mat hiddenBeside(const PersonCluster& c, const cv::Mat& nearer, std::pair<float, float> columns,
                     const ImageBox& window, const CameraIntrinsics& intrinsics, const HogClassifier& classifier,
                     float voxel_size, HiddenSide* side)
{
  *side = HiddenSide::kNone;
  const cv::Size size(classifier.windowWidth(), classifier.windowHeight());
  if (nearer.empty())
    return cv::Mat();
  const cv::Rect person = personInWindow(classifier);
  const int first = std::max(0, person.x), last = std::min(size.width, person.x + person.width);
  const auto hiddenColumn = [&](int column)
  {
    return float(cv::countNonZero(nearer(cv::Rect(column, person.y, 1, person.height)))) >=
           kMinHiddenShare * float(person.height);
  };
  int left = first, right = last;  // the visible columns of the person: [left, right)
  while (left < right && hiddenColumn(left))
    ++left;
  while (right > left && hiddenColumn(right - 1))
    --right;
  const float hidden = 1.0f - float(right - left) / float(last - first);
  if (hidden < kMinSideHidden || hidden > kMaxSideHidden)
    return cv::Mat();
  // Where the cluster's points reach across the window (each a voxel wide), and a voxel's width
  // there: the hidden run must end within that of them.
  const float to_window = float(size.width) / float(window.width);
  const auto [from_px, to_px] = columns;
  const float from_x = (from_px - float(window.x)) * to_window, to_x = (to_px - float(window.x)) * to_window;
  const float voxel_columns = voxel_size * float(intrinsics.fx) / c.centre.z() * to_window;
  const bool left_hidden = left > first && from_x <= float(left) + voxel_columns;
  const bool right_hidden = right < last && to_x >= float(right) - voxel_columns;
  if (!left_hidden && !right_hidden)
    return cv::Mat();
  // The hidden side's margin beyond the person is neutral too: it is beside the occluder.
  cv::Mat beside = cv::Mat::zeros(size, CV_8U);
  if (left_hidden)
    beside.colRange(0, left).setTo(255);
  if (right_hidden)
    beside.colRange(right, size.width).setTo(255);
  *side = left_hidden && (!right_hidden || left - first >= last - right) ? HiddenSide::kLeft : HiddenSide::kRight;
  return beside;
}

// Where a window the (upright) image's left or right border cuts lies outside the image: non-zero
// columns of a windowWidth() x windowHeight() mask. Empty when the window lies inside the image or
// (nearly) all outside it.
cv::Mat outsideImage(const HogClassifier& classifier, const ImageBox& upright, int image_width)
{
  const int width = classifier.windowWidth();
  const auto windowColumns = [&](int image_columns)
  { return int(std::ceil(float(image_columns) * float(width) / float(upright.width))); };
  const int left = upright.x < 0 ? windowColumns(-upright.x) : 0;
  const int right =
      upright.x + upright.width > image_width ? windowColumns(upright.x + upright.width - image_width) : 0;
  if ((left == 0 && right == 0) || left + right >= width)
    return cv::Mat();
  cv::Mat outside = cv::Mat::zeros(classifier.windowHeight(), width, CV_8U);
  if (left > 0)
    outside.colRange(0, left).setTo(255);
  if (right > 0)
    outside.colRange(width - right, width).setTo(255);
  return outside;
}

// A head-based candidate HOG accepts, as a detection; nothing when HOG refuses it or it does not
// project into the image.
std::optional<PersonDetection> hogDetection(const PersonCluster& c, const std::vector<FloorPoint>& points,
                                            const Cloud& voxels, const std::vector<int>& kept, const cv::Mat& bgr,
                                            const CameraIntrinsics& intrinsics, ImageRotation rotation,
                                            const HogClassifier& classifier, const PeopleDetectorParams& params)
{
  Eigen::Vector2f top_px, bottom_px, centre_px;
  if (!project(intrinsics, c.top, top_px) || !project(intrinsics, c.bottom, bottom_px) ||
      !project(intrinsics, c.centre, centre_px))
    return std::nullopt;
  const ImageBox window = classifier.uprightWindow(bgr.size(), top_px, bottom_px, centre_px, rotation);
  if (window.empty())
    return std::nullopt;
  const ImageBox window_in_image = unrotateBox(window, rotation, bgr.cols, bgr.rows);
  const cv::Mat prepared = classifier.prepareWindow(bgr, window_in_image, rotation);
  // What is nearer than the cluster in its window, for the two occlusion rules (the first one looks
  // only at clusters without legs).
  const bool legless_rule = params.occlusion_aware_hog && c.lowest > params.max_feet_height;
  const cv::Mat nearer =
      legless_rule || params.side_occlusion_aware_hog
          ? hiddenByNearerPoints(c, points, window, cv::Size(classifier.windowWidth(), classifier.windowHeight()),
                                 intrinsics, rotation, params.voxel_size)
          : cv::Mat();
  // Standing behind something nearer that hides its lower part: those blocks describe the
  // obstacle, so the visible upper body decides. Hidden blocks are not taken as neutral (the
  // classifier's threshold) but as evidence against, as strong as a typical person's for (an
  // all-hidden window scores at evidence -1): the upper part of a cabinet behind a box is about
  // neutral to HOG (the legs are what it misses), a person's upper body is clearly for.
  const int hidden_from =
      legless_rule ? hiddenFromWindowRow(c, nearer, window, intrinsics, rotation, classifier, params) : 0;
  // A window the image's left or right border cuts holds what the camera did not see there (the
  // visible side mirrored, or padding; prepareWindow): it is also scored with those blocks as
  // neutral. Either reading may be the fairer one (the mirror fits a person seen from the front,
  // not one walking side-on; a block partly outside still shows some of the person), so the better
  // counts.
  const cv::Mat outside = params.border_aware_hog
                              ? outsideImage(classifier, window, rotation == ImageRotation::kNone ? bgr.cols : bgr.rows)
                              : cv::Mat();
  const double neutral = scoreAtEvidence(0.0, classifier.usesPclSvm());
  double confidence = 0.0;
  // Partly hidden at one side by something nearer: those blocks show the occluder, so they are
  // neutral (as outside the image), and the better of that and the plain score counts.
  HiddenSide hidden_side = HiddenSide::kNone;
  const std::pair<float, float> columns = clusterColumns(c, points, intrinsics, rotation, params.voxel_size);
  cv::Mat beside =
      params.side_occlusion_aware_hog && hidden_from == 0
          ? hiddenBeside(c, nearer, columns, window, intrinsics, classifier, params.voxel_size, &hidden_side)
          : cv::Mat();
  if (hidden_from > 0)
  {
    cv::Mat hidden = cv::Mat::zeros(classifier.windowHeight(), classifier.windowWidth(), CV_8U);
    hidden.rowRange(hidden_from, hidden.rows).setTo(255);
    confidence = classifier.scoreVisibleBlocks(prepared, hidden, scoreAtEvidence(-1.0, classifier.usesPclSvm()));
    if (!outside.empty())
      confidence = std::max(confidence, classifier.scoreVisibleBlocks(prepared, outside, neutral));
  }
  else if (!outside.empty())
  {
    double whole = 0.0;
    const double inside = classifier.scoreVisibleBlocks(prepared, outside, neutral, &whole);
    confidence = std::max(whole, inside);
  }
  else
  {
    confidence = classifier.scoreWindow(prepared);
  }
  if (!beside.empty())
  {
    if (!outside.empty())
      beside |= outside;
    double visible_share = 0.0;
    const double visible = classifier.scoreVisibleBlocks(prepared, beside, neutral, nullptr, &visible_share);
    // The person is taken as going on behind the occluder (box) only when that reading counts.
    if (visible_share >= kMinVisibleBlockShare && visible > confidence)
      confidence = visible;
    else
      hidden_side = HiddenSide::kNone;
  }
  if (!std::isfinite(confidence))
    return std::nullopt;
  if (!params.keep_rejected && !(confidence > params.confidence_threshold))
    return std::nullopt;
  bool box_inside = false;
  const std::optional<cv::Rect> box = personBox(top_px, bottom_px, columns, rotation, bgr, hidden_side, &box_inside);
  if (!box)
    return std::nullopt;
  PersonDetection d;
  d.centroid = c.centre;
  d.top = c.top;
  d.bottom = c.bottom;
  d.height = c.height;
  d.distance = c.centre.norm();
  d.confidence = float(confidence);
  d.evidence = personEvidence(confidence, classifier.usesPclSvm());
  d.num_points = c.size();
  d.box.x = box->x;
  d.box.y = box->y;
  d.box.width = box->width;
  d.box.height = box->height;
  d.fully_visible = box_inside && c.lowest <= params.max_feet_height;
  d.histogram_bins_per_channel = params.histogram_bins_per_channel;
  d.color_histogram = colourHistogram(voxels, kept, c.indices, params.histogram_bins_per_channel, bgr, intrinsics);
  return d;
}
}  // namespace

const char* toString(DetectionStatus status)
{
  switch (status)
  {
    case DetectionStatus::kOk:
      return "ok";
    case DetectionStatus::kEmptyCloud:
      return "empty cloud";
    case DetectionStatus::kNoFinitePoints:
      return "no finite points";
    case DetectionStatus::kNotOrganized:
      return "cloud not organized";
    case DetectionStatus::kNoColour:
      return "no colour";
    case DetectionStatus::kImageMismatch:
      return "image mismatch";
    case DetectionStatus::kInvalidIntrinsics:
      return "invalid intrinsics";
    case DetectionStatus::kInvalidGround:
      return "invalid ground plane";
    case DetectionStatus::kInvalidParameters:
      return "invalid parameters";
  }
  return "unknown";
}

PeopleDetector::PeopleDetector(const PeopleDetectorParams& params)
    : params_(params), classifier_(std::make_unique<HogClassifier>(params.svm_file))
{
}

PeopleDetector::~PeopleDetector() = default;

void PeopleDetector::setParams(const PeopleDetectorParams& params)
{
  if (params.svm_file != params_.svm_file)
    classifier_ = std::make_unique<HogClassifier>(params.svm_file);  // a throw leaves the old one
  params_ = params;
}

std::vector<PersonDetection> PeopleDetector::detect(const Cloud& voxels, const cv::Mat& bgr,
                                                    const CameraIntrinsics& intrinsics, const GroundPlane& ground,
                                                    DetectionTimings* timings, DetectionReport* report) const
{
  const Clock::time_point start = Clock::now();
  DetectionTimings local_timings;
  DetectionTimings& t = timings ? *timings : local_timings;
  t = DetectionTimings();
  DetectionReport local_report;
  DetectionReport& r = report ? *report : local_report;
  r = DetectionReport();
  r.ground = ground;
  r.input_points = int(voxels.size());
  auto fail = [&](DetectionStatus status, const std::string& reason)
  {
    r.status = status;
    r.reason = reason;
    t.total_ms = msSince(start);
    return std::vector<PersonDetection>();
  };
  const auto [status, reason] = inputProblem(voxels, bgr, intrinsics, ground, params_);
  if (status != DetectionStatus::kOk)
    return fail(status, reason);

  Clock::time_point stage = Clock::now();
  const GroundSplit split = splitAtGround(voxels, ground, params_.ground_threshold);
  if (split.finite == 0)
    return fail(DetectionStatus::kNoFinitePoints, "every point of the cloud is NaN or infinite");
  r.ground = refinedGround(ground, split, params_);
  const GroundFrame frame(r.ground);
  const std::vector<FloorPoint> points = pointsAboveFloor(voxels, split.kept, frame);
  r.no_ground_points = int(points.size());
  t.ground_ms = msSince(stage);

  stage = Clock::now();
  std::vector<Eigen::Vector3f> positions(points.size());
  std::transform(points.begin(), points.end(), positions.begin(), [](const FloorPoint& p) { return p.position; });
  // Largest first: the clusters of min_cluster_points or more, then the smaller pieces that only
  // take part in the merge of clusters close on the floor (min_fragment_points).
  const std::vector<std::vector<int>> pieces =
      euclideanClusters(positions, params_.cluster_tolerance,
                        std::min(params_.min_fragment_points, params_.min_cluster_points), params_.max_cluster_points);
  const auto first_piece =
      std::find_if(pieces.begin(), pieces.end(),
                   [&](const std::vector<int>& c) { return int(c.size()) < params_.min_cluster_points; });
  const std::vector<std::vector<int>> clusters(pieces.begin(), first_piece);
  r.clusters = int(clusters.size());
  t.clustering_ms = msSince(stage);

  stage = Clock::now();
  const ImageRotation rotation = imageRotation(params_, split.up);
  // Clusters cut by the image's top border may have no head in view: the truncated-person check
  // judges them (landscape images only). A head-based candidate cut by the border that the check
  // took is left to it; one it did not take (a person whose head just touches the border) to HOG.
  TruncatedPersonParams truncated_params;
  truncated_params.voxel_size = params_.voxel_size;
  truncated_params.max_feet_height = params_.max_feet_height;
  truncated_params.max_visible_top = params_.max_height - kHeadHeight;
  std::vector<char> in_truncated(points.size(), 0);
  const std::vector<TruncatedPerson> truncated =
      params_.detect_truncated && rotation == ImageRotation::kNone
          ? findTruncatedPeople(points, clusters, intrinsics, truncated_params, params_.keep_rejected, in_truncated)
          : std::vector<TruncatedPerson>();
  const std::vector<PersonCluster> candidates = personCandidates(
      points, pieces, frame, split.floor_points, in_truncated, intrinsics, rotation, truncated_params, params_, r);
  r.candidates = int(candidates.size() + truncated.size());
  t.subclustering_ms = msSince(stage);

  stage = Clock::now();
  std::vector<PersonDetection> detections;
  for (const TruncatedPerson& person : truncated)
  {
    PersonDetection d = truncatedDetection(person, points, frame, intrinsics, params_.voxel_size);
    d.histogram_bins_per_channel = params_.histogram_bins_per_channel;
    d.color_histogram =
        colourHistogram(voxels, split.kept, person.indices, params_.histogram_bins_per_channel, bgr, intrinsics);
    detections.push_back(std::move(d));
  }
  for (const PersonCluster& c : candidates)
    if (std::optional<PersonDetection> d =
            hogDetection(c, points, voxels, split.kept, bgr, intrinsics, rotation, *classifier_, params_))
      detections.push_back(std::move(*d));
  std::stable_sort(detections.begin(), detections.end(),
                   [](const PersonDetection& a, const PersonDetection& b) { return a.evidence > b.evidence; });
  t.hog_ms = msSince(stage);
  t.total_ms = msSince(start);
  return detections;
}

std::vector<PersonDetection> PeopleDetector::detectOrganized(const Cloud& organized, const CameraIntrinsics& intrinsics,
                                                             const GroundPlane& ground,
                                                             const VoxelFilterParams& voxel_params,
                                                             DetectionTimings* timings, DetectionReport* report) const
{
  const Clock::time_point start = Clock::now();
  DetectionTimings local_timings;
  DetectionTimings& t = timings ? *timings : local_timings;
  DetectionReport local_report;
  DetectionReport& r = report ? *report : local_report;
  auto fail = [&](DetectionStatus status, const std::string& reason)
  {
    t = DetectionTimings();
    r = DetectionReport();
    r.status = status;
    r.reason = reason;
    r.ground = ground;
    r.input_points = int(organized.size());
    t.total_ms = msSince(start);
    return std::vector<PersonDetection>();
  };
  if (organized.empty())
    return fail(DetectionStatus::kEmptyCloud, "the cloud is empty");
  if (organized.height <= 1 || std::size_t(organized.width) * organized.height != organized.size())
    return fail(DetectionStatus::kNotOrganized, "the cloud is not organized (" +
                                                    sizeText(organized.width, organized.height) +
                                                    "); the image is taken from an organized cloud's colours");
  if (int(organized.width) != intrinsics.width || int(organized.height) != intrinsics.height)
    return fail(DetectionStatus::kImageMismatch, "the cloud is " + sizeText(organized.width, organized.height) +
                                                     " but the camera info is for " +
                                                     sizeText(intrinsics.width, intrinsics.height));

  const Clock::time_point stage = Clock::now();
  Cloud& voxels = voxels_;
  cv::Mat& bgr = image_;
  try
  {
    voxel_filter_.setParams(voxel_params);
  }
  catch (const std::invalid_argument& e)
  {
    return fail(DetectionStatus::kInvalidParameters, e.what());
  }
  voxel_filter_.filter(organized, voxels, &bgr);  // the image comes in the same pass
  const double voxel_ms = msSince(stage);
  if (voxels.empty())
    return fail(DetectionStatus::kNoFinitePoints, "no point of the cloud is finite and within the depth range");

  std::vector<PersonDetection> people = detect(voxels, bgr, intrinsics, ground, &t, &r);
  r.input_points = int(organized.size());
  t.voxel_ms = voxel_ms;
  t.total_ms = msSince(start);
  return people;
}

cv::Mat imageFromOrganizedCloud(const Cloud& organized)
{
  cv::Mat bgr(int(organized.height), int(organized.width), CV_8UC3);
  if (organized.size() != std::size_t(organized.width) * organized.height)
    return cv::Mat();
  for (int v = 0; v < bgr.rows; ++v)
  {
    const PointT* p = &organized.points[std::size_t(v) * organized.width];
    unsigned char* out = bgr.ptr<unsigned char>(v);
    for (int u = 0; u < bgr.cols; ++u, out += 3)
    {
      out[0] = p[u].b;
      out[1] = p[u].g;
      out[2] = p[u].r;
    }
  }
  return bgr;
}
}  // namespace rgbd_people_tracking
