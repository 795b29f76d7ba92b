#include "rgbd_people_tracking/detection/euclidean_clustering.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace rgbd_people_tracking
{
namespace
{
// The points sorted by grid cell (a stable radix sort of their cell numbers), over a grid on the
// points' bounding box: the occupied cells in increasing order and where each one's points start.
struct CellIndex
{
  Eigen::Vector3f origin;
  float inv_cell = 1.0f;
  int nx = 0, ny = 0, nz = 0;
  std::vector<int> sorted_points;
  std::vector<int> cells;       // occupied, increasing
  std::vector<int> cell_begin;  // of each occupied cell in sorted_points, then the point count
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
  // Cell numbers must fit the radix sort's 22 bits; a cloud spread over a huge volume takes the hash
  // fallback.
  if (!(cells < 4.0e6))
    return false;
  index.nx = int(extent.x()) + 1;
  index.ny = int(extent.y()) + 1;
  index.nz = int(extent.z()) + 1;
  const std::size_t n = points.size();
  std::vector<int> cell_of_point(n), order(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    const Eigen::Vector3f q = (points[i] - lo) * index.inv_cell;
    cell_of_point[i] = index.cellOf(std::min(int(q.x()), index.nx - 1), std::min(int(q.y()), index.ny - 1),
                                    std::min(int(q.z()), index.nz - 1));
  }
  // Two counting-sort passes of 11 bits each (cell numbers are below 4e6 < 2^22), stable.
  constexpr int kBits = 11, kBuckets = 1 << kBits;
  index.sorted_points.resize(n);
  std::vector<int> count(kBuckets);
  for (int pass = 0; pass < 2; ++pass)
  {
    const int shift = pass * kBits;
    std::fill(count.begin(), count.end(), 0);
    for (std::size_t i = 0; i < n; ++i)
      ++count[(cell_of_point[i] >> shift) & (kBuckets - 1)];
    int sum = 0;
    for (int& c : count)
    {
      const int here = c;
      c = sum;
      sum += here;
    }
    if (pass == 0)
      for (std::size_t i = 0; i < n; ++i)
        order[std::size_t(count[cell_of_point[i] & (kBuckets - 1)]++)] = int(i);
    else
      for (const int i : order)
        index.sorted_points[std::size_t(count[cell_of_point[std::size_t(i)] >> shift]++)] = i;
  }
  index.cells.clear();
  index.cell_begin.clear();
  for (std::size_t s = 0; s < n; ++s)
  {
    const int c = cell_of_point[std::size_t(index.sorted_points[s])];
    if (index.cells.empty() || index.cells.back() != c)
    {
      index.cells.push_back(c);
      index.cell_begin.push_back(int(s));
    }
  }
  index.cell_begin.push_back(int(n));
  return true;
}

// The clusters (each with its point indices in ascending order) within the size limits, largest first.
std::vector<std::vector<int>> finish(std::vector<std::vector<int>> clusters, int min_size, int max_size)
{
  std::vector<std::vector<int>> kept;
  for (auto& c : clusters)
  {
    if (int(c.size()) < min_size || int(c.size()) > max_size)
      continue;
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
    std::sort(cluster.begin(), cluster.end());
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
    if (parent_[b] == a)  // already joined: most close pairs are
      return a;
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
  // Within one cell (same range twice) each pair once; between two cells all pairs. The close
  // partners are collected without a branch (a good part of the tests succeed, at random), then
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
  // Every pair of points closer than the tolerance lies in one cell or in two adjacent ones:
  // each cell is paired with itself and with the 13 neighbours "after" it, so each pair of
  // cells is visited once, for all the points they hold.
  const std::vector<int>& occupied_cells = index.cells;
  const int n_occupied = int(occupied_cells.size());
  // Each cell's own pairs first: most cells then hold one set, which makes the pairs between cells
  // cheaper (joinToOneSet below).
  auto beginOf = [&](int slot) { return index.cell_begin[std::size_t(slot)]; };
  auto endOf = [&](int slot) { return index.cell_begin[std::size_t(slot) + 1]; };
  std::vector<char> one_set(std::size_t(n_occupied), 0);  // per occupied cell
  for (int slot = 0; slot < n_occupied; ++slot)
  {
    const int begin = beginOf(slot), end = endOf(slot);
    linkRanges(begin, end, begin, end);
    const int root = sets.find(begin);
    bool one = true;
    for (int s = begin + 1; s < end; ++s)
      one &= sets.find(s) == root;
    one_set[std::size_t(slot)] = one;
  }
  // The 13 neighbours after a cell: (x+1, y, z), (x-1..x+1, y+1, z) and (x-1..x+1, y-1..y+1, z+1).
  auto closePair = [&](int a, int b)
  {
    const float dx = xs[b] - xs[a], dy = ys[b] - ys[a], dz = zs[b] - zs[a];
    return dx * dx + dy * dy + dz * dz <= tol2;
  };
  // The points of [begin, end) with a close point in [one_begin, one_end), a cell whose points are
  // one set, joined to that set: one close pair per point joins what testing every pair would.
  // `first_only`: stop at the first, when [begin, end) is one set too.
  auto joinToOneSet = [&](int begin, int end, int one_begin, int one_end, bool first_only)
  {
    for (int a = begin; a < end; ++a)
      for (int b = one_begin; b < one_end; ++b)
        if (closePair(a, b))
        {
          sets.uniteWithRoot(sets.find(a), b);
          if (first_only)
            return;
          break;
        }
  };
  const int nx = index.nx, ny = index.ny, nz = index.nz;
  auto linkCellPair = [&](int slot, int other)
  {
    const int begin = beginOf(slot), end = endOf(slot), other_begin = beginOf(other), other_end = endOf(other);
    const bool one = one_set[std::size_t(slot)], other_one = one_set[std::size_t(other)];
    if (one && other_one)  // nearly every pair of cells, on the surfaces the points come from
    {
      if (sets.find(begin) != sets.find(other_begin))
        joinToOneSet(begin, end, other_begin, other_end, true);
    }
    else if (other_one)
      joinToOneSet(begin, end, other_begin, other_end, false);
    else if (one)
      joinToOneSet(other_begin, other_end, begin, end, false);
    else
      linkRanges(begin, end, other_begin, other_end);
  };
  // The cells of a row of the grid (fixed y and z) are consecutive numbers, and the rows a cell's
  // neighbours after it lie in are at fixed offsets from it; as the cells are visited in increasing
  // order, so are those rows, and one cursor per row offset walks the occupied cells once.
  const int row_offsets[4] = {nx, nx * ny - nx, nx * ny, nx * ny + nx};  // (y+1, z), (y-1..y+1, z+1)
  const int row_dy[4] = {1, -1, 0, 1};
  const int row_dz[4] = {0, 1, 1, 1};
  int cursor[4] = {0, 0, 0, 0};
  for (int slot = 0; slot < n_occupied; ++slot)
  {
    const int cell = occupied_cells[std::size_t(slot)];
    const int cx = cell % nx, cy = (cell / nx) % ny, cz = cell / (nx * ny);
    if (cx + 1 < nx && slot + 1 < n_occupied && occupied_cells[std::size_t(slot) + 1] == cell + 1)
      linkCellPair(slot, slot + 1);
    for (int r = 0; r < 4; ++r)
    {
      const int y = cy + row_dy[r], z = cz + row_dz[r];
      if (y < 0 || y >= ny || z >= nz)
        continue;
      const int first = cell + row_offsets[r] - (cx > 0 ? 1 : 0), last = cell + row_offsets[r] + (cx + 1 < nx ? 1 : 0);
      int& c = cursor[r];
      while (c < n_occupied && occupied_cells[std::size_t(c)] < first)
        ++c;
      for (int other = c; other < n_occupied && occupied_cells[std::size_t(other)] <= last; ++other)
        linkCellPair(slot, other);
    }
  }

  // The clusters numbered in cell order (the order their sizes tie in), then filled in point
  // order, so each one's indices come out ascending without a sort.
  std::vector<int> cluster_of_root(n, -1);
  std::vector<int> cluster_sizes;
  for (std::size_t s = 0; s < n; ++s)
  {
    const int root = sets.find(int(s));
    if (cluster_of_root[root] < 0)
    {
      cluster_of_root[root] = int(cluster_sizes.size());
      cluster_sizes.push_back(0);
    }
    ++cluster_sizes[cluster_of_root[root]];
  }
  std::vector<std::vector<int>> clusters(cluster_sizes.size());
  for (std::size_t c = 0; c < clusters.size(); ++c)
    clusters[c].reserve(std::size_t(cluster_sizes[c]));
  std::vector<int> sorted_position(n);
  for (std::size_t s = 0; s < n; ++s)
    sorted_position[std::size_t(index.sorted_points[s])] = int(s);
  for (std::size_t i = 0; i < n; ++i)
    clusters[cluster_of_root[sets.find(sorted_position[i])]].push_back(int(i));
  return finish(std::move(clusters), min_size, max_size);
}
}  // namespace rgbd_people_tracking
