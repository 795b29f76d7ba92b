#include "rgbd_people_tracking/detection/euclidean_clustering.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace rgbd_people_tracking
{
namespace
{
// Point indices sorted by grid cell (counting sort), with the start of each cell: a compressed
// grid over the points' bounding box.
struct CellIndex
{
  Eigen::Vector3f origin;
  float inv_cell = 1.0f;
  int nx = 0, ny = 0, nz = 0;
  std::vector<int> cell_of_point;
  std::vector<int> cell_start;  // nx*ny*nz + 1
  std::vector<int> sorted_points;

  int cellOf(int x, int y, int z) const { return (z * ny + y) * nx + x; }
};

bool buildCellIndex(const std::vector<Eigen::Vector3f>& points, float cell, CellIndex& index)
{
  Eigen::Vector3f lo = points[0], hi = points[0];
  for (const auto& p : points)
  {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  index.origin = lo;
  index.inv_cell = 1.0f / cell;
  const Eigen::Vector3f extent = (hi - lo) * index.inv_cell;
  const double cells = (double(extent.x()) + 1) * (double(extent.y()) + 1) * (double(extent.z()) + 1);
  // A sparse cloud spread over a huge volume would need a huge grid: use the hash fallback.
  if (!(cells < 4.0e6) || cells > 64.0 * double(points.size()) + 1e5)
    return false;
  index.nx = int(extent.x()) + 1;
  index.ny = int(extent.y()) + 1;
  index.nz = int(extent.z()) + 1;
  const std::size_t n_cells = std::size_t(index.nx) * index.ny * index.nz;
  index.cell_of_point.resize(points.size());
  index.cell_start.assign(n_cells + 1, 0);
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    const Eigen::Vector3f q = (points[i] - lo) * index.inv_cell;
    const int c = index.cellOf(std::min(int(q.x()), index.nx - 1), std::min(int(q.y()), index.ny - 1),
                               std::min(int(q.z()), index.nz - 1));
    index.cell_of_point[i] = c;
    ++index.cell_start[c + 1];
  }
  for (std::size_t c = 0; c < n_cells; ++c)
    index.cell_start[c + 1] += index.cell_start[c];
  index.sorted_points.resize(points.size());
  std::vector<int> fill(index.cell_start.begin(), index.cell_start.end() - 1);
  for (std::size_t i = 0; i < points.size(); ++i)
    index.sorted_points[fill[index.cell_of_point[i]]++] = int(i);
  return true;
}

std::vector<std::vector<int>> finish(std::vector<std::vector<int>> clusters, int min_size, int max_size)
{
  std::vector<std::vector<int>> kept;
  for (auto& c : clusters)
  {
    if (int(c.size()) < min_size || int(c.size()) > max_size)
      continue;
    std::sort(c.begin(), c.end());
    kept.push_back(std::move(c));
  }
  std::stable_sort(kept.begin(), kept.end(),
                   [](const std::vector<int>& a, const std::vector<int>& b) { return a.size() > b.size(); });
  return kept;
}

// For clouds a dense grid would not fit: the same search over hashed cells.
std::vector<std::vector<int>> clusterWithHash(const std::vector<Eigen::Vector3f>& points, float tolerance)
{
  auto key = [](std::int64_t x, std::int64_t y, std::int64_t z) {
    return (std::uint64_t(x + (1 << 20)) << 42) | (std::uint64_t(y + (1 << 20)) << 21) | std::uint64_t(z + (1 << 20));
  };
  const float inv = 1.0f / tolerance;
  std::unordered_map<std::uint64_t, std::vector<int>> cells;
  std::vector<Eigen::Vector3i> cell_of(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    const Eigen::Vector3f q = points[i] * inv;
    cell_of[i] = Eigen::Vector3i(int(std::floor(q.x())), int(std::floor(q.y())), int(std::floor(q.z())));
    cells[key(cell_of[i].x(), cell_of[i].y(), cell_of[i].z())].push_back(int(i));
  }
  const float tol2 = tolerance * tolerance;
  std::vector<char> visited(points.size(), 0);
  std::vector<std::vector<int>> clusters;
  for (std::size_t seed = 0; seed < points.size(); ++seed)
  {
    if (visited[seed])
      continue;
    std::vector<int> cluster{int(seed)};
    visited[seed] = 1;
    for (std::size_t head = 0; head < cluster.size(); ++head)
    {
      const int i = cluster[head];
      const Eigen::Vector3i& c = cell_of[i];
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx)
          {
            const auto it = cells.find(key(c.x() + dx, c.y() + dy, c.z() + dz));
            if (it == cells.end())
              continue;
            for (int j : it->second)
              if (!visited[j] && (points[j] - points[i]).squaredNorm() <= tol2)
              {
                visited[j] = 1;
                cluster.push_back(j);
              }
          }
    }
    clusters.push_back(std::move(cluster));
  }
  return clusters;
}
// Disjoint sets over point positions: union by size, path halving.
class DisjointSets
{
public:
  explicit DisjointSets(std::size_t n) : parent_(n), size_(n, 1)
  {
    for (std::size_t i = 0; i < n; ++i)
      parent_[i] = int(i);
  }
  int find(int i)
  {
    while (parent_[i] != i)
    {
      parent_[i] = parent_[parent_[i]];
      i = parent_[i];
    }
    return i;
  }
  // Joins root `a`'s set with `b`'s; returns the joined set's root.
  int uniteWithRoot(int a, int b)
  {
    b = find(b);
    if (a == b)
      return a;
    if (size_[a] < size_[b])
      std::swap(a, b);
    parent_[b] = a;
    size_[a] += size_[b];
    return a;
  }

private:
  std::vector<int> parent_;
  std::vector<int> size_;
};
}  // namespace

std::vector<std::vector<int>> euclideanClusters(const std::vector<Eigen::Vector3f>& points, float tolerance,
                                                int min_size, int max_size)
{
  if (points.empty() || !(tolerance > 0.0f))
    return {};
  CellIndex index;
  if (!buildCellIndex(points, tolerance, index))
    return finish(clusterWithHash(points, tolerance), min_size, max_size);

  // The points copied in cell order, so each cell's points are contiguous in memory.
  const std::size_t n = points.size();
  std::vector<float> xs(n), ys(n), zs(n);
  for (std::size_t s = 0; s < n; ++s)
  {
    const Eigen::Vector3f& p = points[index.sorted_points[s]];
    xs[s] = p.x();
    ys[s] = p.y();
    zs[s] = p.z();
  }
  const float tol2 = tolerance * tolerance;
  DisjointSets sets(n);
  // Every pair of points closer than the tolerance lies in one cell or in two adjacent ones:
  // each cell is paired with itself and with the 13 neighbours "after" it, so each pair of
  // cells is visited once, for all the points they hold.
  static const int kForward[13][3] = {{1, 0, 0},  {-1, 1, 0}, {0, 1, 0},  {1, 1, 0}, {-1, -1, 1},
                                      {0, -1, 1}, {1, -1, 1}, {-1, 0, 1}, {0, 0, 1}, {1, 0, 1},
                                      {-1, 1, 1}, {0, 1, 1},  {1, 1, 1}};
  // Within one cell (same range twice) each pair once; between two cells all pairs. The close
  // partners are collected without a branch (a quarter of the tests succeed, at random), then
  // joined.
  std::vector<int> close(n);
  auto linkRanges = [&](int a_begin, int a_end, int b_begin, int b_end)
  {
    const bool same_cell = a_begin == b_begin;
    for (int a = a_begin; a < a_end; ++a)
    {
      const float x = xs[a], y = ys[a], z = zs[a];
      int found = 0;
      for (int b = same_cell ? a + 1 : b_begin; b < b_end; ++b)
      {
        const float dx = xs[b] - x, dy = ys[b] - y, dz = zs[b] - z;
        close[found] = b;
        found += dx * dx + dy * dy + dz * dz <= tol2;
      }
      if (found == 0)
        continue;
      int root = sets.find(a);
      for (int k = 0; k < found; ++k)
        root = sets.uniteWithRoot(root, close[k]);
    }
  };
  // Each occupied cell's bounding box (stored at its first sorted point): two cells whose boxes are
  // farther apart than the tolerance hold no close pair (float rounding is monotonic, so the box
  // distance computed as the pair distance is never larger than any pair's), and are skipped.
  std::vector<float> box_lo(3 * n), box_hi(3 * n);
  for (std::size_t begin = 0; begin < n;)
  {
    const int cell = index.cell_of_point[index.sorted_points[begin]];
    const std::size_t end = std::size_t(index.cell_start[cell + 1]);
    float* lo = &box_lo[3 * begin];
    float* hi = &box_hi[3 * begin];
    lo[0] = hi[0] = xs[begin];
    lo[1] = hi[1] = ys[begin];
    lo[2] = hi[2] = zs[begin];
    for (std::size_t k = begin + 1; k < end; ++k)
    {
      lo[0] = std::min(lo[0], xs[k]);
      hi[0] = std::max(hi[0], xs[k]);
      lo[1] = std::min(lo[1], ys[k]);
      hi[1] = std::max(hi[1], ys[k]);
      lo[2] = std::min(lo[2], zs[k]);
      hi[2] = std::max(hi[2], zs[k]);
    }
    begin = end;
  }
  auto boxesApart = [&](int a, int b)
  {
    const float* a_lo = &box_lo[3 * std::size_t(a)];
    const float* a_hi = &box_hi[3 * std::size_t(a)];
    const float* b_lo = &box_lo[3 * std::size_t(b)];
    const float* b_hi = &box_hi[3 * std::size_t(b)];
    float gap[3];
    for (int k = 0; k < 3; ++k)
      gap[k] = std::max(0.0f, std::max(b_lo[k] - a_hi[k], a_lo[k] - b_hi[k]));
    return gap[0] * gap[0] + gap[1] * gap[1] + gap[2] * gap[2] > tol2;
  };
  // The occupied cells in increasing cell order (the order of the sorted points).
  const int nx = index.nx, ny = index.ny, nz = index.nz;
  for (std::size_t first = 0; first < n;)
  {
    const int cell = index.cell_of_point[index.sorted_points[first]];
    const int begin = index.cell_start[cell], end = index.cell_start[cell + 1];
    first = std::size_t(end);
    const int cx = cell % nx, cy = (cell / nx) % ny, cz = cell / (nx * ny);
    linkRanges(begin, end, begin, end);
    for (const auto& d : kForward)
    {
      const int x = cx + d[0], y = cy + d[1], z = cz + d[2];
      if (x < 0 || y < 0 || x >= nx || y >= ny || z >= nz)
        continue;
      const int other = index.cellOf(x, y, z);
      const int other_begin = index.cell_start[other], other_end = index.cell_start[other + 1];
      if (other_begin != other_end && !boxesApart(begin, other_begin))
        linkRanges(begin, end, other_begin, other_end);
    }
  }

  std::vector<int> cluster_of_root(n, -1);
  std::vector<std::vector<int>> clusters;
  for (std::size_t s = 0; s < n; ++s)
  {
    const int root = sets.find(int(s));
    if (cluster_of_root[root] < 0)
    {
      cluster_of_root[root] = int(clusters.size());
      clusters.emplace_back();
    }
    clusters[cluster_of_root[root]].push_back(index.sorted_points[s]);
  }
  return finish(std::move(clusters), min_size, max_size);
}
}  // namespace rgbd_people_tracking
