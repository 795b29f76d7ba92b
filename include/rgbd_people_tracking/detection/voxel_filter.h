// Voxel grid with a depth range (paper 3.1): a cloud of roughly constant density.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "rgbd_people_tracking/detection/types.h"

namespace rgbd_people_tracking
{
namespace detail
{
struct VoxelSum  // a voxel's running sums while filtering
{
  float x = 0.0f, y = 0.0f, z = 0.0f;
  std::uint32_t r = 0, g = 0, b = 0, n = 0;
};
struct DepthImageConstants;  // depth_image_proc's constants for one depth image
// Consecutive pixels of a depth image row in one voxel (pixels without a point aside), from where
// it starts to where the next one does (the row's run starts); its sums come from the row's
// prefix sums.
struct DepthRun
{
  std::uint64_t key = 0;
  std::int32_t voxel = -1;
};
struct ColourPrefixSums  // of a depth image row's pixels' blue, green and red, before each pixel
{
  std::vector<std::int32_t> blue, green, red;
};
template <class DepthSum, class MomentSum>
struct DepthPrefixSums  // of a depth image row's depths and of u times them, before each pixel
{
  std::vector<DepthSum> depth;
  std::vector<MomentSum> moment;
};
}  // namespace detail

struct VoxelFilterParams
{
  float voxel_size = 0.06f;  // m
  float min_depth = 0.5f;    // along the optical axis (z), m
  float max_depth = 9.0f;
};

// The same voxels as pcl::VoxelGrid (cells floor(p / voxel_size), one centroid per occupied cell),
// several times faster: one pass over the points with a hash table of voxels, and on organized
// clouds neighbouring pixels of a row usually fall in the voxel of the previous one, which skips
// the hash look-up. Not safe to call filter() or filterDepthImage() on one object from two threads
// at once.
class VoxelFilter
{
public:
  // Throws std::invalid_argument when voxel_size is not positive or the depth range is empty.
  explicit VoxelFilter(const VoxelFilterParams& params = VoxelFilterParams());
  void setParams(const VoxelFilterParams& params);
  const VoxelFilterParams& params() const { return params_; }

  // One point (centroid, mean colour) per occupied voxel; NaN/inf points are skipped. Organized
  // input is walked row by row; the output is unorganized (height 1), in the input's frame,
  // voxels in the order their first point appears.
  void filter(const Cloud& input, Cloud& output) const;

  // The same, and in the same pass over the points the organized cloud's colours into `bgr`
  // (CV_8UC3, height x width: the RGB frame, see imageFromOrganizedCloud); `bgr` is released
  // when the cloud is not organized.
  void filter(const Cloud& input, Cloud& output, cv::Mat* bgr) const;

  // The same voxels straight from a registered depth image, in one pass over its pixels, without
  // the XYZRGB cloud: `depth` is CV_16UC1 (millimetres, 0 = no depth) or CV_32FC1 (metres,
  // NaN/inf = no depth), in the RGB camera's frame with `intrinsics` (its size is the depth
  // image's); `bgr` is the RGB image (CV_8UC3) giving each pixel's colour: the same size, or k
  // times it (pixel (u, v) takes the colour at (k u, k v)), or empty (black voxels). The pixel's point is the float
  // depth_image_proc's point_cloud_xyzrgb computes, so this gives the cells and centroids filter() gives on that cloud.
  // The output has an empty header. Throws std::invalid_argument with depthImageProblem()'s sentence on bad input.
  void filterDepthImage(const cv::Mat& depth, const CameraIntrinsics& intrinsics, const cv::Mat& bgr,
                        Cloud& output) const;

private:
  // The cloud's pass over its points: row_at(v) gives row v's reader (z, x, y and addColour of
  // pixel u; CloudRow, the only reader since the depth image has a pass of its own).
  template <class RowAt>
  void accumulate(std::size_t rows, std::size_t width, bool organized, RowAt&& row_at) const;
  // The depth image's own pass: the voxel keys of a row's pixels first, then its runs of pixels in
  // one voxel; colour_row_at(v) gives the colour of pixel (0, v), the next pixel's bgr_stride bytes on.
  template <class Depth, class ColourRowAt>
  void accumulateDepthImage(const cv::Mat& depth, const detail::DepthImageConstants& constants, std::size_t bgr_stride,
                            ColourRowAt&& colour_row_at) const;
  void writeVoxels(Cloud& output) const;  // the accumulated sums as centroids and mean colours

  VoxelFilterParams params_;
  // Scratch space reused between calls (the hash table, the sums), so a frame costs no allocation.
  mutable std::vector<std::uint64_t> slot_keys_;
  mutable std::vector<std::int32_t> slot_voxels_;
  mutable std::vector<detail::VoxelSum> sums_;
  mutable std::vector<std::uint64_t> above_key_;
  mutable std::vector<std::int32_t> above_voxel_;
  // The depth image pass's: the voxel keys of a row's pixels, the runs of this row and of the
  // row above (their keys and voxels), where this row's runs start, and the run of each pixel of
  // both rows.
  mutable std::vector<std::uint64_t> row_keys_;
  mutable std::vector<detail::DepthRun> runs_, above_runs_;
  mutable std::vector<std::int32_t> run_starts_;
  mutable std::vector<std::int32_t> run_of_, above_run_of_;
  // A row's sums before each pixel: of depths and of u times them, of colours and of points.
  // Millimetres sum to integers (a row's depths to at most 8192 x 65535 < 2^31, u times them to
  // 2^13 times more): exact, as doubles are, and cheaper. Float metres sum in doubles.
  mutable detail::DepthPrefixSums<std::int32_t, std::int64_t> millimetre_sums_;
  mutable detail::DepthPrefixSums<double, double> metre_sums_;
  mutable detail::ColourPrefixSums prefix_colour_;
  mutable std::vector<std::int32_t> prefix_n_;
  mutable std::vector<unsigned char> black_row_;  // colours of a depth image without RGB
};

// Why filterDepthImage cannot read these images (empty, wrong type, wider than 8192 pixels, sizes
// that disagree, intrinsics that are not finite and positive), or an empty string when it can.
std::string depthImageProblem(const cv::Mat& depth, const CameraIntrinsics& intrinsics, const cv::Mat& bgr);

// The registered depth image of an organized cloud (each pixel's z): CV_32FC1 in metres (NaN
// without depth) or CV_16UC1 rounded to millimetres (0 without depth, at most 65.535 m).
cv::Mat depthImageFromOrganizedCloud(const Cloud& organized, int type);
}  // namespace rgbd_people_tracking
