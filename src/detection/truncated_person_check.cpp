#include "rgbd_people_tracking/detection/truncated_person_check.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rgbd_people_tracking
{
namespace
{
// The trunk band: points this high over the floor and up (legs and hips below).
constexpr float kTrunkBottom = 0.75f;
constexpr float kSliceHeight = 0.12f;  // two voxels: the width is measured per slice
constexpr int kMinSlicePoints = 3;
constexpr int kMinTrunkSlices = 2;
constexpr int kMinProfileBins = 4;  // across-view bins of the trunk's front profile
constexpr float kMinFill = 0.75f;   // share of the profile's bins holding points (a door frame's gap)
constexpr int kMaxSplits = 3;
constexpr float kMinRidge = 0.05f;  // m: where two people touch lies this much behind both their fronts
// Where the trunk's axis lies behind its nearest point: a trunk with arms is about 0.6 m wide and
// 0.25 m deep, so seen across a width w it reaches about (0.85 - w) / 2 towards the sensor (0.12 m
// from the front, 0.3 m side-on, where an arm hangs in front), within these bounds.
constexpr float kTrunkGirth = 0.85f;
constexpr float kMinAxisBehind = 0.08f, kMaxAxisBehind = 0.32f;
constexpr float kTypicalNonPlanarMargin = 0.3f;  // below max_planar_share for score 1
constexpr float kLineTolerance = 0.01f;          // m, plus the depth noise
constexpr int kLines = 2;

float voxelPixels(const CameraIntrinsics& k, float voxel_size, float z)
{
  return voxel_size * float(k.fy) / z;
}

float rowOf(const CameraIntrinsics& k, const Eigen::Vector3f& p)
{
  return float(k.fy * p.y() / p.z() + k.cy);
}

// How many rows above a voxel's centroid its cell can reach. The cell is voxel_size deep as well
// as high, and near the image's top or bottom the rays are oblique, so it spans
// voxel_px * (1 + |y / z|) rows there; its points (a neck, a collar) may all lie at its far end.
float cellRowsAbove(const CameraIntrinsics& k, float voxel_size, const Eigen::Vector3f& p)
{
  return voxelPixels(k, voxel_size, p.z()) * (1.0f + std::fabs(p.y() / p.z()));
}

// Floor coordinates of a cluster relative to the line of sight through its mean: across the view
// and along it (distance from the sensor).
struct SightAxes
{
  Eigen::Vector2f along, across;
  SightAxes(const std::vector<FloorPoint>& points, const std::vector<int>& indices)
  {
    Eigen::Vector2f mean = Eigen::Vector2f::Zero();
    for (int i : indices)
      mean += points[i].floor;
    mean /= float(indices.size());
    along = mean.norm() > 1e-3f ? Eigen::Vector2f(mean.normalized()) : Eigen::Vector2f(0.0f, 1.0f);
    across = Eigen::Vector2f(-along.y(), along.x());
  }
  float acrossOf(const FloorPoint& p) const { return across.dot(p.floor); }
  float alongOf(const FloorPoint& p) const { return along.dot(p.floor); }
};

// Splits a cluster wider than a person at its thinnest trunk column, away from both ends.
void splitWide(const std::vector<FloorPoint>& points, const std::vector<int>& indices,
               const TruncatedPersonParams& params, int depth, std::vector<std::vector<int>>& pieces)
{
  const SightAxes axes(points, indices);
  float lo = std::numeric_limits<float>::max(), hi = std::numeric_limits<float>::lowest();
  for (int i : indices)
  {
    lo = std::min(lo, axes.acrossOf(points[i]));
    hi = std::max(hi, axes.acrossOf(points[i]));
  }
  const float width = hi - lo + params.voxel_size;
  if (width <= params.max_width || depth >= kMaxSplits)
  {
    pieces.push_back(indices);
    return;
  }
  const int bins = std::max(1, int(std::ceil((hi - lo) / params.voxel_size)) + 1);
  std::vector<float> front(bins, std::numeric_limits<float>::max());
  for (int i : indices)
    if (points[i].height >= kTrunkBottom)
    {
      float& f = front[std::clamp(int((axes.acrossOf(points[i]) - lo) / params.voxel_size), 0, bins - 1)];
      f = std::min(f, axes.alongOf(points[i]));
    }
  // Two people side by side: their fronts are nearer than where they touch (arms, at the depth of
  // their axes). A wall or a cabinet has no such ridge.
  const int margin = int(std::ceil(params.min_width / params.voxel_size));
  int best = -1;
  float best_rise = kMinRidge;
  for (int b = margin; b < bins - margin; ++b)
  {
    if (front[b] == std::numeric_limits<float>::max())
      continue;
    const float left = *std::min_element(front.begin(), front.begin() + b);
    const float right = *std::min_element(front.begin() + b + 1, front.end());
    const float rise = front[b] - std::max(left, right);
    if (rise > best_rise)
    {
      best_rise = rise;
      best = b;
    }
  }
  if (best < 0)
  {
    pieces.push_back(indices);
    return;
  }
  const float cut = lo + (float(best) + 0.5f) * params.voxel_size;
  std::vector<int> left, right;
  for (int i : indices)
    (axes.acrossOf(points[i]) < cut ? left : right).push_back(i);
  for (const std::vector<int>* side : {&left, &right})
    if (!side->empty())
      splitWide(points, *side, params, depth + 1, pieces);
}

// Share of the points (floor coordinates) within `tolerance` of one or two straight lines, the
// lines drawn through pairs of `seeds`: near 1 for a wall, a door frame or a cabinet (vertical flat
// faces, a corner is two), well below for a trunk with arms (rounded surfaces, a different outline
// at each height).
float shareOnTwoLines(const std::vector<Eigen::Vector2f>& pts, const std::vector<Eigen::Vector2f>& seeds,
                      float tolerance)
{
  std::vector<char> taken(pts.size(), 0);
  int on_lines = 0;
  for (int line = 0; line < kLines; ++line)
  {
    int best = 0;
    Eigen::Vector2f best_normal = Eigen::Vector2f::Zero();
    float best_offset = 0.0f;
    for (std::size_t i = 0; i < seeds.size(); ++i)
      for (std::size_t j = i + 1; j < seeds.size(); ++j)
      {
        const Eigen::Vector2f dir = seeds[j] - seeds[i];
        if (dir.norm() < 1e-3f)
          continue;
        const Eigen::Vector2f normal = Eigen::Vector2f(-dir.y(), dir.x()).normalized();
        const float offset = normal.dot(seeds[i]);
        int inliers = 0;
        for (std::size_t k = 0; k < pts.size(); ++k)
          if (!taken[k] && std::fabs(normal.dot(pts[k]) - offset) <= tolerance)
            ++inliers;
        if (inliers > best)
        {
          best = inliers;
          best_normal = normal;
          best_offset = offset;
        }
      }
    if (best == 0)
      break;
    for (std::size_t k = 0; k < pts.size(); ++k)
      if (!taken[k] && std::fabs(best_normal.dot(pts[k]) - best_offset) <= tolerance)
        taken[k] = 1;
    on_lines += best;
  }
  return pts.empty() ? 1.0f : float(on_lines) / float(pts.size());
}

TruncatedPersonVerdict judge(const std::vector<FloorPoint>& points, const std::vector<int>& indices,
                             const CameraIntrinsics& k, const TruncatedPersonParams& params)
{
  TruncatedPersonVerdict v;
  TruncatedPerson& t = v.found;
  t.indices = indices;
  auto reject = [&](const std::string& why)
  {
    v.reason = why;
    return v;
  };
  t.top_height = std::numeric_limits<float>::lowest();
  t.lowest = std::numeric_limits<float>::max();
  bool runs_out_of_bottom = false, cut_by_side = false;
  for (int i : indices)
  {
    const FloorPoint& p = points[i];
    t.top_height = std::max(t.top_height, p.height);
    t.lowest = std::min(t.lowest, p.height);
    const float voxel_px = voxelPixels(k, params.voxel_size, p.position.z());
    if (rowOf(k, p.position) + 0.75f * voxel_px >= float(k.height - 1) - params.border_margin_px)
      runs_out_of_bottom = true;
    const float column = float(k.fx * p.position.x() / p.position.z() + k.cx);
    if (column - 0.75f * voxel_px <= params.border_margin_px ||
        column + 0.75f * voxel_px >= float(k.width - 1) - params.border_margin_px)
      cut_by_side = true;
  }
  if (t.top_height < params.min_visible_top)
    return reject("too low to hold a trunk");
  if (t.top_height > params.max_visible_top)
    return reject("too tall");
  if (t.lowest > params.max_feet_height && !runs_out_of_bottom)
    return reject("neither on the floor nor running out of the image's bottom");

  const SightAxes axes(points, indices);
  // What stands on the floor in view shows its legs there: a coat hanging on a rack is as wide and
  // as round as a trunk, and the rack's pole reaches the floor, but a pole is no pair of legs.
  if (t.lowest <= params.max_feet_height && legsWidthAcross(points, indices, axes.across) < kMinLegsWidth)
    return reject("on the floor on a pole, not on legs (a coat rack)");
  const float band_bottom = std::max(kTrunkBottom, t.lowest);
  const int slices = std::max(1, int(std::ceil((t.top_height - band_bottom) / kSliceHeight)));
  std::vector<float> slice_lo(slices, std::numeric_limits<float>::max());
  std::vector<float> slice_hi(slices, std::numeric_limits<float>::lowest());
  std::vector<int> slice_count(slices, 0);
  float lo = std::numeric_limits<float>::max(), hi = std::numeric_limits<float>::lowest();
  for (int i : indices)
  {
    const FloorPoint& p = points[i];
    if (p.height < band_bottom)
      continue;
    const int s = std::clamp(int((p.height - band_bottom) / kSliceHeight), 0, slices - 1);
    const float a = axes.acrossOf(p);
    slice_lo[s] = std::min(slice_lo[s], a);
    slice_hi[s] = std::max(slice_hi[s], a);
    ++slice_count[s];
    lo = std::min(lo, a);
    hi = std::max(hi, a);
  }
  std::vector<float> widths;
  for (int s = 0; s < slices; ++s)
    if (slice_count[s] >= kMinSlicePoints)
      widths.push_back(slice_hi[s] - slice_lo[s] + params.voxel_size);
  if (int(widths.size()) < kMinTrunkSlices)
    return reject("too little trunk in view");
  std::nth_element(widths.begin(), widths.begin() + widths.size() / 2, widths.end());
  t.width = widths[widths.size() / 2];
  if (t.width < params.min_width)
    return reject("narrower than a trunk");
  if (t.width > params.max_width)
    return reject("wider than a trunk");

  // The trunk's front: the nearest point of each across-view bin.
  const int bins = int(std::floor((hi - lo) / params.voxel_size)) + 1;
  if (bins < kMinProfileBins)
    return reject("too few columns for a depth profile");
  std::vector<float> front(bins, std::numeric_limits<float>::max());
  std::vector<Eigen::Vector2f> seeds(bins), band;
  for (int i : indices)
    if (points[i].height >= band_bottom)
    {
      band.push_back(points[i].floor);
      const int b = std::clamp(int((axes.acrossOf(points[i]) - lo) / params.voxel_size), 0, bins - 1);
      if (axes.alongOf(points[i]) < front[b])
      {
        front[b] = axes.alongOf(points[i]);
        seeds[b] = points[i].floor;
      }
    }
  int filled = 0;
  for (float& f : front)
    if (f < std::numeric_limits<float>::max())
      ++filled;
  if (float(filled) < kMinFill * float(bins))
    return reject("gaps across the trunk (posts, a frame)");
  std::vector<Eigen::Vector2f> filled_seeds;
  for (int b = 0; b < bins; ++b)
    if (front[b] < std::numeric_limits<float>::max())
      filled_seeds.push_back(seeds[b]);
  const int nearest = int(std::min_element(front.begin(), front.end()) - front.begin());
  const float range = axes.alongOf(points[indices[0]]);
  const float tolerance = kLineTolerance + 1.425e-3f * range * range;
  t.planar_share = shareOnTwoLines(band, filled_seeds, tolerance);
  if (t.planar_share > (cut_by_side ? params.max_planar_share_at_side : params.max_planar_share))
    return reject("flat faces (a wall, a frame, a cabinet)");

  const float axis = front[nearest] + std::clamp(0.5f * (kTrunkGirth - t.width), kMinAxisBehind, kMaxAxisBehind);
  t.floor_position = axes.across * (0.5f * (lo + hi)) + axes.along * axis;

  const float shape_term = std::clamp((params.max_planar_share - t.planar_share) / kTypicalNonPlanarMargin, 0.0f, 1.0f);
  const float width_term = t.width >= 0.28f && t.width <= 0.65f ? 1.0f : 0.5f;
  t.score = shape_term * width_term;
  v.person = true;
  return v;
}
}  // namespace

float legsWidthAcross(const std::vector<FloorPoint>& points, const std::vector<int>& indices,
                      const Eigen::Vector2f& across)
{
  float lo = std::numeric_limits<float>::max(), hi = std::numeric_limits<float>::lowest();
  for (int i : indices)
    if (points[i].height <= kLegsTop)
    {
      const float x = across.dot(points[i].floor);
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  return hi >= lo ? hi - lo : 0.0f;
}

bool touchesTopBorder(const std::vector<FloorPoint>& points, const std::vector<int>& indices,
                      const CameraIntrinsics& intrinsics, const TruncatedPersonParams& params)
{
  for (int i : indices)
  {
    const Eigen::Vector3f& p = points[i].position;
    if (!(p.z() > 1e-3f))
      continue;
    if (rowOf(intrinsics, p) - cellRowsAbove(intrinsics, params.voxel_size, p) <= params.border_margin_px)
      return true;
  }
  return false;
}

std::vector<TruncatedPersonVerdict> checkTruncatedPeople(const std::vector<FloorPoint>& points,
                                                         const std::vector<int>& cluster,
                                                         const CameraIntrinsics& intrinsics,
                                                         const TruncatedPersonParams& params)
{
  std::vector<TruncatedPersonVerdict> verdicts;
  if (cluster.empty())
    return verdicts;
  std::vector<std::vector<int>> pieces;
  splitWide(points, cluster, params, 0, pieces);
  for (const std::vector<int>& piece : pieces)
    if (touchesTopBorder(points, piece, intrinsics, params))
      verdicts.push_back(judge(points, piece, intrinsics, params));
  return verdicts;
}
}  // namespace rgbd_people_tracking
