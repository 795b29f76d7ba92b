#include "rgbd_people_tracking/detection/head_based_subclustering.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rgbd_people_tracking
{
GroundFrame::GroundFrame(const GroundPlane& plane)
{
  up = plane.upNormal();
  const float norm = plane.coefficients.head<3>().norm();
  sensor_height = std::fabs(plane.coefficients[3]) / norm;
  // Across the view: perpendicular to up and to the optical axis (x in landscape, y in portrait).
  Eigen::Vector3f across = Eigen::Vector3f::UnitZ().cross(up);
  if (across.norm() < 0.1f)  // looking straight down: any horizontal axis will do
    across = Eigen::Vector3f::UnitX() - up * up.x();
  lateral = across.normalized();
  forward = up.cross(lateral).normalized();
}

PersonCluster makePersonCluster(const std::vector<FloorPoint>& points, std::vector<int> indices,
                                const GroundFrame& frame)
{
  PersonCluster c;
  c.indices = std::move(indices);
  c.height = -std::numeric_limits<float>::max();
  c.lowest = std::numeric_limits<float>::max();
  c.min_lateral = std::numeric_limits<float>::max();
  c.max_lateral = -std::numeric_limits<float>::max();
  for (int i : c.indices)
  {
    const FloorPoint& p = points[i];
    c.height = std::max(c.height, p.height);
    c.lowest = std::min(c.lowest, p.height);
    c.min_lateral = std::min(c.min_lateral, p.floor.x());
    c.max_lateral = std::max(c.max_lateral, p.floor.x());
  }
  // The head is taken as the top eighth of the person (PCL's head centroid).
  const float head_threshold = c.height - c.height / 8.0f;
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  int n = 0;
  for (int i : c.indices)
  {
    if (points[i].height > head_threshold || c.height <= 0.0f)
    {
      sum += points[i].position;
      ++n;
    }
  }
  c.head_centroid = sum / float(std::max(n, 1));
  c.bottom = frame.projectToFloor(c.head_centroid);
  c.top = c.bottom + frame.up * c.height;
  c.centre = c.bottom + frame.up * (0.5f * c.height);
  c.floor_position = frame.floorOf(c.bottom);
  return c;
}

namespace
{
// PCL's HeightMap2D::compute: the highest point of each bin along the lateral axis, local maxima
// of that profile sorted by height, then maxima closer on the floor than `min_distance` to a
// higher one dropped. Returns the FloorPoint indices of the remaining maxima (the heads).
std::vector<int> headsOf(const std::vector<FloorPoint>& points, const PersonCluster& cluster, float bin_size,
                         float min_distance)
{
  const std::size_t n_bins = std::size_t((cluster.max_lateral - cluster.min_lateral) / bin_size) + 1;
  std::vector<int> buckets(n_bins, 0);        // height in 1/60 m, truncated as PCL does
  std::vector<int> bucket_point(n_bins, -1);  // the point that set it
  for (int i : cluster.indices)
  {
    const std::size_t b = std::min(n_bins - 1, std::size_t((points[i].floor.x() - cluster.min_lateral) / bin_size));
    const float h60 = std::fabs(points[i].height) * 60.0f;
    if (h60 > float(buckets[b]))
    {
      buckets[b] = int(h60);
      bucket_point[b] = i;
    }
  }
  if (n_bins < 2)
    return {};

  // Local maxima, kept sorted by decreasing height; a plateau counts once, at its middle.
  std::vector<int> maxima;  // bucket indices
  auto insertSorted = [&](int value_bucket, int stored_bucket)
  {
    std::size_t t = 0;
    while (t < maxima.size() && buckets[value_bucket] < buckets[maxima[t]])
      ++t;
    maxima.insert(maxima.begin() + t, stored_bucket);
  };
  const int size = int(n_bins);
  int left = buckets[0];
  int offset = 0;
  if (buckets[0] > buckets[1])
    maxima.push_back(0);
  int i = 1;
  while (i < size - 1)
  {
    const int right = buckets[i + 1];
    if (buckets[i] > left && buckets[i] > right)
    {
      insertSorted(i, i - int(offset / 2.0f + 0.5f));
      left = buckets[i + 1];
      i += 2;
      offset = 0;
    }
    else
    {
      if (buckets[i] == right)
      {
        ++offset;
      }
      else
      {
        left = buckets[i];
        offset = 0;
      }
      ++i;
    }
  }
  if (buckets[size - 1] > left)
    insertSorted(size - 1, std::min(size - 1, i - int(offset / 2.0f + 0.5f)));

  // Drop maxima too close on the floor to any higher maximum (PCL compares with all of them).
  std::vector<int> heads;
  for (std::size_t m = 0; m < maxima.size(); ++m)
  {
    const int p = bucket_point[maxima[m]];
    if (p < 0)
      continue;
    bool good = true;
    for (std::size_t k = 0; k < m && good; ++k)
    {
      const int q = bucket_point[maxima[k]];
      if (q >= 0 && (points[p].floor - points[q].floor).norm() < min_distance)
        good = false;
    }
    if (good)
      heads.push_back(p);
  }
  return heads;
}

// PCL's createSubClusters: each point goes to the first head within heads_minimum_distance on
// the floor; heads with more than min_points points become clusters.
void splitAmongHeads(const std::vector<FloorPoint>& points, const PersonCluster& cluster, const std::vector<int>& heads,
                     const GroundFrame& frame, const SubclusteringParams& params, std::vector<PersonCluster>& out)
{
  std::vector<std::vector<int>> members(heads.size());
  for (int i : cluster.indices)
  {
    for (std::size_t h = 0; h < heads.size(); ++h)
    {
      if ((points[i].floor - points[heads[h]].floor).norm() < params.heads_minimum_distance)
      {
        members[h].push_back(i);
        break;
      }
    }
  }
  for (auto& m : members)
    if (int(m.size()) > params.min_points)
      out.push_back(makePersonCluster(points, std::move(m), frame));
}

// PCL's mergeClustersCloseInFloorCoordinates (one level: i absorbs its unused close followers).
std::vector<PersonCluster> mergeCloseOnFloor(const std::vector<FloorPoint>& points, std::vector<PersonCluster> clusters,
                                             const GroundFrame& frame, float merge_distance)
{
  const std::size_t n = clusters.size();
  std::vector<std::vector<std::size_t>> connected(n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      if ((clusters[i].floor_position - clusters[j].floor_position).norm() < merge_distance)
        connected[i].push_back(j);

  std::vector<char> used(n, 0);
  std::vector<PersonCluster> out;
  for (std::size_t i = 0; i < n; ++i)
  {
    if (used[i])
      continue;
    used[i] = 1;
    if (connected[i].empty())
    {
      out.push_back(std::move(clusters[i]));
      continue;
    }
    std::vector<int> indices = clusters[i].indices;
    for (std::size_t j : connected[i])
    {
      if (used[j])
        continue;
      used[j] = 1;
      indices.insert(indices.end(), clusters[j].indices.begin(), clusters[j].indices.end());
    }
    out.push_back(makePersonCluster(points, std::move(indices), frame));
  }
  return out;
}
}  // namespace

std::vector<PersonCluster> headBasedSubclustering(const std::vector<FloorPoint>& points,
                                                  const std::vector<std::vector<int>>& clusters,
                                                  const GroundFrame& frame, const SubclusteringParams& params)
{
  std::vector<PersonCluster> person_clusters;
  for (const auto& indices : clusters)
  {
    if (indices.empty())
      continue;
    PersonCluster c = makePersonCluster(points, indices, frame);
    if (c.height <= params.max_height)
      person_clusters.push_back(std::move(c));
  }
  person_clusters = mergeCloseOnFloor(points, std::move(person_clusters), frame, params.merge_distance);
  // Pieces smaller than a cluster (min_fragment_points) count only as parts of a merged one.
  person_clusters.erase(std::remove_if(person_clusters.begin(), person_clusters.end(),
                                       [&](const PersonCluster& c) { return c.size() < params.min_points; }),
                        person_clusters.end());

  std::vector<PersonCluster> out;
  const int min_points_to_split = int(float(params.min_points) * 1.5f);
  for (auto& c : person_clusters)
  {
    if (!(c.height > params.min_height && c.height < params.max_height))
      continue;
    if (c.size() > min_points_to_split)
    {
      const std::vector<int> heads = headsOf(points, c, params.bin_size, params.heads_minimum_distance);
      if (heads.size() > 1)
      {
        splitAmongHeads(points, c, heads, frame, params, out);
        continue;
      }
    }
    out.push_back(std::move(c));
  }
  return out;
}
}  // namespace rgbd_people_tracking
