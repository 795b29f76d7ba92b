// The detection path from depth images: VoxelFilter::filterDepthImage must give the voxels the
// cloud path gives on the cloud depth_image_proc builds from the same images (same cells, same
// centroids), and so the same detections, on rendered frames and on five_people.pcd rebuilt as a
// depth image with its intrinsics.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <stdexcept>
#include <tuple>

#include "rendered_scene.h"
#include "rgbd_people_tracking/detection/cloud_io.h"
#include "rgbd_people_tracking/detection/people_detector.h"
#include "rgbd_people_tracking/detection/voxel_filter.h"

using namespace rgbd_people_tracking;

namespace
{
const std::string kCloudFile = std::string(SHARED_DATA_DIR) + "/five_people.pcd";
// shared/data/README.md: the floor and the five people PCL's reference run accepts.
const GroundPlane kFivePeopleGround(Eigen::Vector4f(-0.0103586f, 0.997011f, 0.0765573f, -1.26614f));
const std::vector<Eigen::Vector3f> kFivePeople = {{-0.924f, 0.202f, 2.166f},
                                                  {-0.597f, 0.225f, 2.416f},
                                                  {0.470f, 0.201f, 2.644f},
                                                  {0.123f, 0.157f, 2.883f},
                                                  {0.758f, 0.231f, 1.928f}};
const GroundPlane kRenderedFloor(Eigen::Vector4f(0.0f, -1.0f, 0.0f, 1.3f));
constexpr float kCentroidTolerance = 1e-4f;  // m

// The reference: the organized XYZRGB cloud depth_image_proc's point_cloud_xyzrgb builds from
// these images (its depth_conversions.h convert(), transcribed), which the cloud path then filters;
// an RGB image k times the depth image's size gives the colour at (k u, k v), as the renderer's
// clouds take it.
template <typename T>
Cloud depthImageProcCloud(const cv::Mat& depth, const CameraIntrinsics& k, const cv::Mat& bgr)
{
  const float center_x = float(k.cx), center_y = float(k.cy);
  const double unit_scaling = std::is_same<T, std::uint16_t>::value ? double(0.001f) : 1.0;
  const float constant_x = float(unit_scaling / k.fx), constant_y = float(unit_scaling / k.fy);
  const int k_rgb = bgr.cols / depth.cols;
  Cloud cloud(std::uint32_t(depth.cols), std::uint32_t(depth.rows));
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u)
    {
      const T d = depth.at<T>(v, u);
      PointT& p = cloud.at(u, v);
      const cv::Vec3b c = bgr.at<cv::Vec3b>(k_rgb * v, k_rgb * u);
      p.b = c[0];
      p.g = c[1];
      p.r = c[2];
      const bool valid = std::is_same<T, std::uint16_t>::value ? d != 0 : std::isfinite(float(d));
      if (!valid)
      {
        p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
        continue;
      }
      p.x = (u - center_x) * d * constant_x;
      p.y = (v - center_y) * d * constant_y;
      p.z = std::is_same<T, std::uint16_t>::value ? d * 0.001f : float(d);
    }
  return cloud;
}

Cloud cloudPathVoxels(const cv::Mat& depth, const CameraIntrinsics& k, const cv::Mat& bgr)
{
  const Cloud cloud = depth.type() == CV_16UC1 ? depthImageProcCloud<std::uint16_t>(depth, k, bgr)
                                               : depthImageProcCloud<float>(depth, k, bgr);
  Cloud voxels;
  VoxelFilter().filter(cloud, voxels);
  return voxels;
}

Cloud imagePathVoxels(const cv::Mat& depth, const CameraIntrinsics& k, const cv::Mat& bgr)
{
  Cloud voxels;
  VoxelFilter().filterDepthImage(depth, k, bgr, voxels);
  return voxels;
}

using Cell = std::tuple<int, int, int>;
Cell cellOf(const PointT& p, float size)
{
  return Cell(int(std::floor(p.x / size)), int(std::floor(p.y / size)), int(std::floor(p.z / size)));
}

// One to one, each voxel of one path with a voxel of the other whose centroid is within
// `tolerance` (searched in its cell and the neighbouring ones: a centroid, a float mean, may round
// across its cell's face), with the same mean colour; so the same occupied cells.
::testing::AssertionResult sameVoxels(const Cloud& image_path, const Cloud& cloud_path, float tolerance)
{
  if (image_path.size() != cloud_path.size())
    return ::testing::AssertionFailure() << image_path.size() << " voxels from the image, " << cloud_path.size()
                                         << " from the cloud";
  const float size = VoxelFilterParams().voxel_size;
  std::map<Cell, std::vector<std::size_t>> cloud_cells;
  for (std::size_t i = 0; i < cloud_path.size(); ++i)
    cloud_cells[cellOf(cloud_path[i], size)].push_back(i);
  std::vector<bool> used(cloud_path.size(), false);
  for (const PointT& p : image_path)
  {
    const auto [cx, cy, cz] = cellOf(p, size);
    int best = -1;
    float best_distance = tolerance;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz)
        {
          const auto it = cloud_cells.find(Cell(cx + dx, cy + dy, cz + dz));
          if (it == cloud_cells.end())
            continue;
          for (std::size_t i : it->second)
          {
            const float d = (p.getVector3fMap() - cloud_path[i].getVector3fMap()).norm();
            if (!used[i] && d <= best_distance)
            {
              best = int(i);
              best_distance = d;
            }
          }
        }
    if (best < 0)
      return ::testing::AssertionFailure()
             << "no voxel of the cloud path within " << tolerance << " m of " << p.getVector3fMap().transpose();
    used[best] = true;
    const PointT& q = cloud_path[best];
    if (p.r != q.r || p.g != q.g || p.b != q.b)
      return ::testing::AssertionFailure() << "colours differ at " << p.getVector3fMap().transpose();
  }
  return ::testing::AssertionSuccess();
}

// The same people in the same order (best first), centroids within `tolerance`, the same scores.
::testing::AssertionResult sameDetections(const std::vector<PersonDetection>& a, const std::vector<PersonDetection>& b,
                                          float tolerance)
{
  if (a.size() != b.size())
    return ::testing::AssertionFailure() << a.size() << " vs " << b.size() << " people";
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    const float d = (a[i].centroid - b[i].centroid).norm();
    if (!(d <= tolerance))
      return ::testing::AssertionFailure() << "person " << i << ": centroids " << d << " m apart";
    if (!(std::fabs(a[i].confidence - b[i].confidence) <= 1e-3f))
      return ::testing::AssertionFailure()
             << "person " << i << ": scores " << a[i].confidence << " vs " << b[i].confidence;
  }
  return ::testing::AssertionSuccess();
}

struct RenderedCase
{
  const char* name;
  std::vector<test::RenderedPerson> people;
  std::vector<test::RenderedPanel> panels;
  CameraIntrinsics intrinsics;
};

CameraIntrinsics offCentreQvga()
{
  CameraIntrinsics k = CameraIntrinsics().scaledTo(320, 240);
  k.cx += 7.3;  // a principal point off the centre, with fx != fy
  k.cy -= 4.1;
  k.fy *= 1.02;
  return k;
}

TEST(DepthImageVoxels, RenderedFramesGiveTheCloudPathsVoxelsAndCandidates)
{
  const std::vector<RenderedCase> cases = {
      {"two people", {{-1.0f, 3.0f, 1.80f}, {0.8f, 4.0f, 1.65f}}, {}, CameraIntrinsics()},
      {"touching people and a wall",
       {{-0.2f, 3.0f, 1.75f}, {0.2f, 3.0f, 1.70f}, {1.2f, 5.5f, 1.9f}},
       {{-2.0f, -0.9f, 2.5f, 0.8f}},
       CameraIntrinsics()},
      {"off-centre QVGA", {{-0.5f, 2.5f, 1.70f}, {0.9f, 6.0f, 1.85f}}, {}, offCentreQvga()},
  };
  PeopleDetectorParams params;
  params.keep_rejected = true;  // rendered cylinders are not for HOG to judge: compare every candidate
  const PeopleDetector detector(params);
  for (const RenderedCase& c : cases)
  {
    const Cloud rendered = test::renderScene(c.people, 1.3f, c.panels, c.intrinsics);
    const cv::Mat bgr = imageFromOrganizedCloud(rendered);
    for (int type : {CV_32FC1, CV_16UC1})
    {
      SCOPED_TRACE(std::string(c.name) + (type == CV_32FC1 ? ", 32FC1" : ", 16UC1"));
      const cv::Mat depth = depthImageFromOrganizedCloud(rendered, type);
      const Cloud from_image = imagePathVoxels(depth, c.intrinsics, bgr);
      const Cloud from_cloud = cloudPathVoxels(depth, c.intrinsics, bgr);
      ASSERT_GT(from_image.size(), 500u);
      EXPECT_TRUE(sameVoxels(from_image, from_cloud, kCentroidTolerance));
      const auto people_image = detector.detect(from_image, bgr, c.intrinsics, kRenderedFloor);
      const auto people_cloud = detector.detect(from_cloud, bgr, c.intrinsics, kRenderedFloor);
      EXPECT_GE(people_image.size(), c.people.size());
      EXPECT_TRUE(sameDetections(people_image, people_cloud, kCentroidTolerance));
    }
  }
}

TEST(DepthImageVoxels, RgbImageTwiceTheDepthResolutionGivesTheColourAtTwiceThePixel)
{
  const CameraIntrinsics vga, qvga = vga.scaledTo(320, 240);
  const std::vector<test::RenderedPerson> people = {{-0.6f, 3.0f, 1.80f}, {0.7f, 3.5f, 1.65f}};
  const Cloud rendered = test::renderScene(people, 1.3f, {}, qvga);
  const cv::Mat bgr_vga = imageFromOrganizedCloud(test::renderScene(people, 1.3f, {}, vga));
  const cv::Mat depth = depthImageFromOrganizedCloud(rendered, CV_16UC1);
  const Cloud from_image = imagePathVoxels(depth, qvga, bgr_vga);
  ASSERT_GT(from_image.size(), 500u);
  EXPECT_TRUE(sameVoxels(from_image, cloudPathVoxels(depth, qvga, bgr_vga), kCentroidTolerance));
}

TEST(DepthImageVoxels, WithoutAnRgbImageTheVoxelsAreBlack)
{
  const Cloud rendered = test::renderScene({{0.0f, 3.0f, 1.75f}});
  const cv::Mat depth = depthImageFromOrganizedCloud(rendered, CV_32FC1);
  const Cloud coloured = imagePathVoxels(depth, CameraIntrinsics(), imageFromOrganizedCloud(rendered));
  const Cloud black = imagePathVoxels(depth, CameraIntrinsics(), cv::Mat());
  ASSERT_EQ(black.size(), coloured.size());
  for (std::size_t i = 0; i < black.size(); ++i)
  {
    EXPECT_EQ(black[i].getVector3fMap(), coloured[i].getVector3fMap());
    EXPECT_EQ(black[i].r + black[i].g + black[i].b, 0);
  }
}

TEST(DepthImageVoxels, DepthRangeAndMissingDepthAreHonoured)
{
  const CameraIntrinsics k;
  cv::Mat depth(k.height, k.width, CV_16UC1, cv::Scalar(0));
  depth(cv::Rect(0, 0, 100, 100)).setTo(400);     // 0.4 m: nearer than min_depth
  depth(cv::Rect(200, 0, 100, 100)).setTo(9500);  // 9.5 m: beyond max_depth
  depth(cv::Rect(400, 300, 60, 60)).setTo(2000);
  Cloud voxels;
  VoxelFilter().filterDepthImage(depth, k, cv::Mat(), voxels);
  ASSERT_FALSE(voxels.empty());
  for (const PointT& p : voxels)
    EXPECT_NEAR(p.z, 2.0f, 1e-4f);
  EXPECT_TRUE(sameVoxels(voxels, cloudPathVoxels(depth, k, cv::Mat(k.height, k.width, CV_8UC3, cv::Scalar(0))),
                         kCentroidTolerance));
}

TEST(DepthImageVoxels, BadImagesAreRefusedWithAReason)
{
  const CameraIntrinsics k;
  const cv::Mat depth(k.height, k.width, CV_32FC1, cv::Scalar(2.0f));
  const cv::Mat bgr(k.height, k.width, CV_8UC3, cv::Scalar(0, 0, 0));
  EXPECT_EQ(depthImageProblem(depth, k, bgr), "");
  CameraIntrinsics no_focal = k, nan_focal = k, other_size = k;
  no_focal.fx = 0.0;
  nan_focal.fy = std::numeric_limits<double>::quiet_NaN();
  other_size.width = 320;
  EXPECT_NE(depthImageProblem(cv::Mat(), k, bgr).find("empty"), std::string::npos);
  EXPECT_NE(depthImageProblem(cv::Mat(k.height, k.width, CV_8UC1), k, bgr).find("16UC1"), std::string::npos);
  EXPECT_NE(depthImageProblem(depth, no_focal, bgr).find("fx"), std::string::npos);
  EXPECT_NE(depthImageProblem(depth, nan_focal, bgr).find("fx"), std::string::npos);
  EXPECT_NE(depthImageProblem(depth, other_size, bgr).find("320x480"), std::string::npos);
  EXPECT_NE(depthImageProblem(depth, k, cv::Mat(240, 320, CV_8UC3)).find("RGB"), std::string::npos);
  EXPECT_NE(depthImageProblem(depth, k, cv::Mat(960, 1400, CV_8UC3)).find("RGB"), std::string::npos);
  EXPECT_EQ(depthImageProblem(depth, k, cv::Mat(960, 1280, CV_8UC3)), "");
  Cloud out;
  EXPECT_THROW(VoxelFilter().filterDepthImage(depth, no_focal, bgr, out), std::invalid_argument);
}

class FivePeopleAsDepthImage : public ::testing::Test
{
protected:
  void SetUp() override
  {
    if (!std::ifstream(kCloudFile).good())
      GTEST_SKIP() << "missing test data file " << kCloudFile;
    cloud_ = loadPcdFile(kCloudFile);
    bgr_ = imageFromOrganizedCloud(*cloud_);
  }
  Cloud::Ptr cloud_;
  cv::Mat bgr_;
  const CameraIntrinsics intrinsics_;  // Kinect VGA, the frame's (README)
  const PeopleDetector detector_;
};

TEST_F(FivePeopleAsDepthImage, MetresGiveTheCloudPathsVoxelsAndTheFivePeople)
{
  const cv::Mat depth = depthImageFromOrganizedCloud(*cloud_, CV_32FC1);
  const Cloud from_image = imagePathVoxels(depth, intrinsics_, bgr_);
  const Cloud from_cloud = cloudPathVoxels(depth, intrinsics_, bgr_);
  ASSERT_GT(from_image.size(), 5000u);
  EXPECT_TRUE(sameVoxels(from_image, from_cloud, kCentroidTolerance));
  const auto people_image = detector_.detect(from_image, bgr_, intrinsics_, kFivePeopleGround);
  const auto people_cloud = detector_.detect(from_cloud, bgr_, intrinsics_, kFivePeopleGround);
  EXPECT_TRUE(sameDetections(people_image, people_cloud, kCentroidTolerance));
  // And they are the five people the original cloud gives (PCL's reference centres).
  ASSERT_EQ(people_image.size(), kFivePeople.size());
  for (const Eigen::Vector3f& expected : kFivePeople)
  {
    float nearest = std::numeric_limits<float>::infinity();
    for (const PersonDetection& p : people_image)
      nearest = std::min(nearest, (p.centroid - expected).norm());
    EXPECT_LT(nearest, 0.15f) << expected.transpose();
  }
}

TEST_F(FivePeopleAsDepthImage, MillimetresGiveTheCloudPathsVoxelsAndTheSamePeopleWithinRounding)
{
  const cv::Mat millimetres = depthImageFromOrganizedCloud(*cloud_, CV_16UC1);
  const Cloud from_image = imagePathVoxels(millimetres, intrinsics_, bgr_);
  EXPECT_TRUE(sameVoxels(from_image, cloudPathVoxels(millimetres, intrinsics_, bgr_), kCentroidTolerance));
  // Rounding z to 1 mm moves points by at most 0.5 mm along their ray: the people found in
  // metres are found in millimetres, within that.
  const Cloud from_metres = imagePathVoxels(depthImageFromOrganizedCloud(*cloud_, CV_32FC1), intrinsics_, bgr_);
  EXPECT_NEAR(double(from_image.size()), double(from_metres.size()), 0.02 * from_metres.size());
  const auto people_mm = detector_.detect(from_image, bgr_, intrinsics_, kFivePeopleGround);
  const auto people_m = detector_.detect(from_metres, bgr_, intrinsics_, kFivePeopleGround);
  ASSERT_EQ(people_mm.size(), kFivePeople.size());
  ASSERT_EQ(people_m.size(), kFivePeople.size());
  for (const PersonDetection& p : people_mm)
  {
    float nearest = std::numeric_limits<float>::infinity();
    for (const PersonDetection& q : people_m)
      nearest = std::min(nearest, (p.centroid - q.centroid).norm());
    EXPECT_LT(nearest, 0.01f) << p.centroid.transpose();
  }
}
}  // namespace

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
