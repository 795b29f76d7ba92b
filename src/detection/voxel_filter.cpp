#include "rgbd_people_tracking/detection/voxel_filter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace rgbd_people_tracking
{
namespace
{
using detail::VoxelSum;

// Voxel coordinates are packed in 21 bits each: +-2^20 voxels is +-63 km at 6 cm.
constexpr float kMaxVoxelCoordinate = float(1 << 20) - 1.0f;
constexpr std::uint64_t kEmptyKey = ~std::uint64_t(0);

inline int floorToInt(float v)
{
  const int i = static_cast<int>(v);
  return i - (v < static_cast<float>(i));
}

inline std::uint64_t packKey(int ix, int iy, int iz)
{
  constexpr int kOffset = 1 << 20;
  return (std::uint64_t(std::uint32_t(ix + kOffset)) << 42) | (std::uint64_t(std::uint32_t(iy + kOffset)) << 21) |
         std::uint64_t(std::uint32_t(iz + kOffset));
}

inline void addTo(VoxelSum& v, float x, float y, float z, std::uint32_t r, std::uint32_t g, std::uint32_t b,
                  std::uint32_t n)
{
  v.x += x;
  v.y += y;
  v.z += z;
  v.r += r;
  v.g += g;
  v.b += b;
  v.n += n;
}

inline std::size_t hashSlot(std::uint64_t key, int bits)
{
  return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> (64 - bits));
}

// Voxel index of each occupied voxel key: open addressing with linear probing, grown (and
// rebuilt) when half full. Its slot arrays are the filter's reusable scratch space.
class VoxelTable
{
public:
  VoxelTable(std::vector<std::uint64_t>& keys, std::vector<std::int32_t>& slots, std::vector<VoxelSum>& voxels)
      : keys_(keys), slots_(slots), voxels_(voxels)
  {
    bits_ = 14;
    while ((std::size_t(1) << bits_) < keys_.size())
      ++bits_;
    if (keys_.size() != (std::size_t(1) << bits_))
    {
      keys_.assign(std::size_t(1) << bits_, kEmptyKey);
      slots_.assign(std::size_t(1) << bits_, -1);
    }
    else
    {
      std::fill(keys_.begin(), keys_.end(), kEmptyKey);
    }
  }

  // Out of line: the hot loop of filter() stays small enough to keep its sums in registers.
  __attribute__((noinline)) std::int32_t find(std::uint64_t key)
  {
    if (voxels_.size() * 2 >= keys_.size())
      grow();
    const std::size_t mask = keys_.size() - 1;
    std::size_t slot = hashSlot(key, bits_);
    while (keys_[slot] != kEmptyKey)
    {
      if (keys_[slot] == key)
        return slots_[slot];
      slot = (slot + 1) & mask;
    }
    keys_[slot] = key;
    slots_[slot] = static_cast<std::int32_t>(voxels_.size());
    voxels_.emplace_back();
    return slots_[slot];
  }

private:
  void grow()
  {
    ++bits_;
    std::vector<std::uint64_t> old_keys(std::size_t(1) << bits_, kEmptyKey);
    std::vector<std::int32_t> old_slots(std::size_t(1) << bits_, -1);
    old_keys.swap(keys_);
    old_slots.swap(slots_);
    const std::size_t mask = keys_.size() - 1;
    for (std::size_t s = 0; s < old_keys.size(); ++s)
    {
      if (old_keys[s] == kEmptyKey)
        continue;
      std::size_t slot = hashSlot(old_keys[s], bits_);
      while (keys_[slot] != kEmptyKey)
        slot = (slot + 1) & mask;
      keys_[slot] = old_keys[s];
      slots_[slot] = old_slots[s];
    }
  }

  std::vector<std::uint64_t>& keys_;
  std::vector<std::int32_t>& slots_;
  std::vector<VoxelSum>& voxels_;
  int bits_ = 14;
};

// One row of an organized cloud (or the whole of an unorganized one), as accumulate() reads it.
struct CloudRow
{
  const PointT* points;
  float z(std::size_t u) const { return points[u].z; }
  float x(std::size_t u) const { return points[u].x; }
  float y(std::size_t u) const { return points[u].y; }
  void addColour(std::size_t u, std::uint32_t& r, std::uint32_t& g, std::uint32_t& b) const
  {
    r += points[u].r;
    g += points[u].g;
    b += points[u].b;
  }
};

// One row of a registered depth image and of its BGR image. The point of pixel (u, v) is the one
// depth_image_proc::convert computes, with the same operations in the same order (so the same
// floats): x = (u - cx) * depth * constant_x, z = depth in metres; no depth (0 mm, NaN) is NaN.
template <class Depth>
struct DepthRow
{
  const Depth* depth;
  const unsigned char* bgr;  // the RGB row of this depth row
  std::size_t bgr_stride;    // bytes from one depth pixel's colour to the next one's
  float center_x, v_minus_center_y, constant_x, constant_y;

  static bool valid(std::uint16_t d) { return d != 0; }
  static bool valid(float d) { return std::isfinite(d); }
  static float toMetres(std::uint16_t d) { return d * 0.001f; }
  static float toMetres(float d) { return d; }

  float z(std::size_t u) const
  {
    return valid(depth[u]) ? toMetres(depth[u]) : std::numeric_limits<float>::quiet_NaN();
  }
  float x(std::size_t u) const { return (float(int(u)) - center_x) * depth[u] * constant_x; }
  float y(std::size_t u) const { return v_minus_center_y * depth[u] * constant_y; }
  void addColour(std::size_t u, std::uint32_t& r, std::uint32_t& g, std::uint32_t& b) const
  {
    const unsigned char* c = bgr + bgr_stride * u;
    r += c[2];
    g += c[1];
    b += c[0];
  }
};

void checkParams(const VoxelFilterParams& p)
{
  if (!(p.voxel_size > 0.0f) || !std::isfinite(p.voxel_size))
    throw std::invalid_argument("voxel filter: voxel_size must be positive, got " + std::to_string(p.voxel_size));
  if (!(p.min_depth <= p.max_depth))
    throw std::invalid_argument("voxel filter: min_depth (" + std::to_string(p.min_depth) +
                                ") must not exceed max_depth (" + std::to_string(p.max_depth) + ")");
}
}  // namespace

VoxelFilter::VoxelFilter(const VoxelFilterParams& params)
{
  setParams(params);
}

void VoxelFilter::setParams(const VoxelFilterParams& params)
{
  checkParams(params);
  params_ = params;
}

void VoxelFilter::filter(const Cloud& input, Cloud& output) const
{
  filter(input, output, nullptr);
}

void VoxelFilter::filter(const Cloud& input, Cloud& output, cv::Mat* bgr) const
{
  const bool organized = input.height > 1 && std::size_t(input.width) * input.height == input.size();
  const std::size_t width = organized ? input.width : input.size();
  const std::size_t rows = organized ? input.height : 1;
  const bool fill_image = bgr != nullptr && organized;
  if (bgr)
  {
    if (fill_image)
      bgr->create(int(rows), int(width), CV_8UC3);
    else
      bgr->release();
  }
  accumulate(rows, width, organized,
             [&](std::size_t v)
             {
               const PointT* row = input.points.data() + v * width;
               if (fill_image)
               {
                 unsigned char* out = bgr->ptr<unsigned char>(int(v));
                 for (std::size_t u = 0; u < width; ++u, out += 3)
                 {
                   out[0] = row[u].b;
                   out[1] = row[u].g;
                   out[2] = row[u].r;
                 }
               }
               return CloudRow{row};
             });
  writeVoxels(output);
  output.header = input.header;
}

void VoxelFilter::filterDepthImage(const cv::Mat& depth, const CameraIntrinsics& intrinsics, const cv::Mat& bgr,
                                   Cloud& output) const
{
  const std::string problem = depthImageProblem(depth, intrinsics, bgr);
  if (!problem.empty())
    throw std::invalid_argument("voxel filter: " + problem);
  const std::size_t width = std::size_t(depth.cols), rows = std::size_t(depth.rows);
  const unsigned char* black = nullptr;
  if (bgr.empty())
  {
    black_row_.assign(3 * width, 0);
    black = black_row_.data();
  }
  // An RGB image k times the depth image's size: pixel (u, v) takes the colour at (k u, k v).
  const std::size_t k = bgr.empty() ? 1 : std::size_t(bgr.cols) / width;
  const std::size_t bgr_stride = black ? 0 : 3 * k;
  // depth_image_proc's constants, in its types, so that every point is the very float it computes.
  const bool millimetres = depth.type() == CV_16UC1;
  const double unit = millimetres ? double(0.001f) : 1.0;
  const float constant_x = float(unit / intrinsics.fx), constant_y = float(unit / intrinsics.fy);
  const float center_x = float(intrinsics.cx), center_y = float(intrinsics.cy);
  auto colours = [&](std::size_t v) { return black ? black : bgr.ptr<unsigned char>(int(k * v)); };
  if (millimetres)
    accumulate(rows, width, true,
               [&](std::size_t v)
               {
                 return DepthRow<std::uint16_t>{depth.ptr<std::uint16_t>(int(v)), colours(v), bgr_stride, center_x,
                                                float(int(v)) - center_y,         constant_x, constant_y};
               });
  else
    accumulate(rows, width, true,
               [&](std::size_t v)
               {
                 return DepthRow<float>{depth.ptr<float>(int(v)), colours(v), bgr_stride, center_x,
                                        float(int(v)) - center_y, constant_x, constant_y};
               });
  writeVoxels(output);
  output.header = pcl::PCLHeader();
}

std::string depthImageProblem(const cv::Mat& depth, const CameraIntrinsics& intrinsics, const cv::Mat& bgr)
{
  if (depth.empty())
    return "the depth image is empty";
  if (depth.type() != CV_16UC1 && depth.type() != CV_32FC1)
    return "the depth image must be 16UC1 (mm) or 32FC1 (m), got OpenCV type " + std::to_string(depth.type());
  if (!(std::isfinite(intrinsics.fx) && intrinsics.fx > 0.0 && std::isfinite(intrinsics.fy) && intrinsics.fy > 0.0 &&
        std::isfinite(intrinsics.cx) && std::isfinite(intrinsics.cy)))
    return "the intrinsics need finite positive fx, fy and finite cx, cy";
  if (intrinsics.width != depth.cols || intrinsics.height != depth.rows)
    return "the depth image is " + std::to_string(depth.cols) + "x" + std::to_string(depth.rows) +
           ", its intrinsics are for " + std::to_string(intrinsics.width) + "x" + std::to_string(intrinsics.height);
  const bool whole_multiple =
      bgr.cols >= depth.cols && bgr.cols % depth.cols == 0 && bgr.rows == bgr.cols / depth.cols * depth.rows;
  if (!bgr.empty() && (bgr.type() != CV_8UC3 || !whole_multiple))
    return "the RGB image must be CV_8UC3 and the depth image's size or a whole multiple of it (registered), got " +
           std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) + " of OpenCV type " + std::to_string(bgr.type()) +
           " for a " + std::to_string(depth.cols) + "x" + std::to_string(depth.rows) + " depth image";
  return std::string();
}

cv::Mat depthImageFromOrganizedCloud(const Cloud& organized, int type)
{
  if (type != CV_16UC1 && type != CV_32FC1)
    throw std::invalid_argument("depthImageFromOrganizedCloud: the type must be CV_16UC1 or CV_32FC1");
  cv::Mat depth(int(organized.height), int(organized.width), type);
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u)
    {
      const float z = organized.points[std::size_t(v) * organized.width + std::size_t(u)].z;
      const bool valid = std::isfinite(z) && z > 0.0f;
      if (type == CV_32FC1)
        depth.at<float>(v, u) = valid ? z : std::numeric_limits<float>::quiet_NaN();
      else
        depth.at<std::uint16_t>(v, u) = valid ? std::uint16_t(std::min(65535.0f, std::round(z * 1000.0f))) : 0;
    }
  return depth;
}

template <class RowAt>
void VoxelFilter::accumulate(std::size_t rows, std::size_t width, bool organized, RowAt&& row_at) const
{
  const float inv = 1.0f / params_.voxel_size;
  const float min_depth = params_.min_depth, max_depth = params_.max_depth;
  std::vector<VoxelSum>& voxels = sums_;
  voxels.clear();
  VoxelTable table(slot_keys_, slot_voxels_, voxels);

  // Organized input: a point usually falls in the voxel of its left neighbour (a box test on
  // p / voxel_size, the very product the voxel index is the floor of, so no conversion), or
  // else in that of the pixel above it, so most points need neither a floor nor a hash look-up.
  std::vector<std::uint64_t>& above_key = above_key_;
  std::vector<std::int32_t>& above_voxel = above_voxel_;
  above_key.assign(organized ? width : 0, kEmptyKey);
  above_voxel.assign(organized ? width : 0, -1);

  for (std::size_t v = 0; v < rows; ++v)
  {
    const auto row = row_at(v);
    // The current voxel's box in voxel units, and its sums kept in registers until it changes.
    float lo_x = 1.0f, lo_y = 1.0f, lo_z = 1.0f, hi_x = 0.0f, hi_y = 0.0f, hi_z = 0.0f;  // empty
    std::uint64_t key = kEmptyKey;
    std::int32_t current = -1;
    float sx = 0.0f, sy = 0.0f, sz = 0.0f;
    std::uint32_t sr = 0, sg = 0, sb = 0, sn = 0;
    for (std::size_t u = 0; u < width; ++u)
    {
      const float z = row.z(u);
      // NaN fails both comparisons, so this also drops points without depth.
      if (!(z >= min_depth && z <= max_depth))
        continue;
      const float x = row.x(u), y = row.y(u);
      const float fx = x * inv, fy = y * inv, fz = z * inv;
      const bool same_voxel = fx >= lo_x && fx < hi_x && fy >= lo_y && fy < hi_y && fz >= lo_z && fz < hi_z;
      if (!same_voxel)
      {
        if (current >= 0)
        {
          addTo(voxels[current], sx, sy, sz, sr, sg, sb, sn);
          sx = sy = sz = 0.0f;
          sr = sg = sb = sn = 0;
        }
        current = -1;
        // Also false for NaN and inf.
        if (!(std::fabs(fx) < kMaxVoxelCoordinate && std::fabs(fy) < kMaxVoxelCoordinate &&
              std::fabs(fz) < kMaxVoxelCoordinate))
        {
          lo_x = 1.0f;
          hi_x = 0.0f;
          continue;
        }
        const int ix = floorToInt(fx), iy = floorToInt(fy), iz = floorToInt(fz);
        key = packKey(ix, iy, iz);
        current = organized && above_key[u] == key ? above_voxel[u] : table.find(key);
        lo_x = float(ix);
        lo_y = float(iy);
        lo_z = float(iz);
        hi_x = lo_x + 1.0f;
        hi_y = lo_y + 1.0f;
        hi_z = lo_z + 1.0f;
      }
      if (organized)
      {
        above_key[u] = key;
        above_voxel[u] = current;
      }
      sx += x;
      sy += y;
      sz += z;
      row.addColour(u, sr, sg, sb);
      ++sn;
    }
    if (current >= 0)
      addTo(voxels[current], sx, sy, sz, sr, sg, sb, sn);
  }
}

void VoxelFilter::writeVoxels(Cloud& output) const
{
  const std::vector<VoxelSum>& voxels = sums_;
  output.points.resize(voxels.size());
  for (std::size_t i = 0; i < voxels.size(); ++i)
  {
    const VoxelSum& v = voxels[i];
    PointT& q = output.points[i];
    const float inv_n = 1.0f / static_cast<float>(v.n);
    q.x = v.x * inv_n;
    q.y = v.y * inv_n;
    q.z = v.z * inv_n;
    const std::uint32_t half = v.n / 2;
    q.r = static_cast<std::uint8_t>((v.r + half) / v.n);
    q.g = static_cast<std::uint8_t>((v.g + half) / v.n);
    q.b = static_cast<std::uint8_t>((v.b + half) / v.n);
    q.a = 255;
  }
  output.width = static_cast<std::uint32_t>(output.points.size());
  output.height = 1;
  output.is_dense = true;
}
}  // namespace rgbd_people_tracking
