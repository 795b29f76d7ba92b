// VoxelFilter::filterDepthImage computes the voxel keys of a row (and, for millimetres, its sums
// of depths) eight pixels at a time (AVX2, when the CPU has it) and the pixels left over one at a
// time: both must give the same cells and centroids. A
// row whose width is no multiple of eight takes its last pixels the one-at-a-time way; the same
// pixels in a wider image with no depth past them take the eight-at-a-time way.
#include <gtest/gtest.h>

#include <limits>

#include "rendered_scene.h"
#include "rgbd_people_tracking/detection/people_detector.h"
#include "rgbd_people_tracking/detection/voxel_filter.h"

using namespace rgbd_people_tracking;

namespace
{
TEST(DepthImageRowTail, PixelsPastTheLastFullBlockOfEightGiveTheSameVoxels)
{
  // People and a wall reaching the image's right border, where the narrow image's tail lies.
  const CameraIntrinsics wide;  // 640 wide: eight-pixel blocks only
  const Cloud rendered =
      test::renderScene({{0.9f, 2.5f, 1.75f}, {1.4f, 3.5f, 1.80f}}, 1.3f, {{0.5f, 3.0f, 4.0f, 2.5f}}, wide);
  const cv::Mat bgr = imageFromOrganizedCloud(rendered);
  CameraIntrinsics narrow = wide;
  narrow.width = wide.width - 3;  // 79 blocks of eight, then 5 pixels one at a time
  const cv::Rect kept(0, 0, narrow.width, narrow.height);
  for (int type : {CV_16UC1, CV_32FC1})
  {
    SCOPED_TRACE(type == CV_16UC1 ? "16UC1" : "32FC1");
    cv::Mat depth = depthImageFromOrganizedCloud(rendered, type);
    const cv::Mat narrow_depth = depth(kept).clone();
    depth(cv::Rect(narrow.width, 0, wide.width - narrow.width, wide.height))
        .setTo(type == CV_16UC1 ? 0.0 : std::numeric_limits<double>::quiet_NaN());
    Cloud from_wide, from_narrow;
    VoxelFilter().filterDepthImage(depth, wide, bgr, from_wide);
    VoxelFilter().filterDepthImage(narrow_depth, narrow, bgr(kept).clone(), from_narrow);
    ASSERT_GT(from_wide.size(), 500u);
    ASSERT_EQ(from_narrow.size(), from_wide.size());
    for (std::size_t i = 0; i < from_wide.size(); ++i)
    {
      EXPECT_EQ(from_narrow[i].getVector3fMap(), from_wide[i].getVector3fMap()) << "voxel " << i;
      EXPECT_EQ(from_narrow[i].rgba, from_wide[i].rgba) << "voxel " << i;
    }
  }
}
}  // namespace

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
