// The voxel filter: one centroid per occupied voxel (the voxels of pcl::VoxelGrid), NaN/inf and
// out-of-range points dropped, the same result for an organized cloud and its points unorganized.
#include <gtest/gtest.h>

#include <fstream>
#include <limits>
#include <map>
#include <pcl/filters/voxel_grid.h>
#include <random>
#include <tuple>

#include "rgbd_people_tracking/detection/cloud_io.h"
#include "rgbd_people_tracking/detection/people_detector.h"
#include "rgbd_people_tracking/detection/voxel_filter.h"

using namespace rgbd_people_tracking;

namespace
{
const std::string kCloudFile = std::string(SHARED_DATA_DIR) + "/five_people.pcd";

using VoxelKey = std::tuple<int, int, int>;

VoxelKey keyOf(const PointT& p, float size)
{
  // The same product and floor as pcl::VoxelGrid.
  const float inv = 1.0f / size;
  return VoxelKey(int(std::floor(p.x * inv)), int(std::floor(p.y * inv)), int(std::floor(p.z * inv)));
}

// An organized 64x48 "depth image" of a tilted wall with a box in front, plus colour.
Cloud makeOrganizedScene()
{
  Cloud cloud;
  cloud.width = 64;
  cloud.height = 48;
  cloud.points.resize(64 * 48);
  for (int v = 0; v < 48; ++v)
    for (int u = 0; u < 64; ++u)
    {
      PointT& p = cloud.points[v * 64 + u];
      const float z = (u > 20 && u < 40 && v > 10 && v < 30) ? 1.5f : 2.0f + 0.01f * u;
      p.x = (u - 32) * z / 50.0f;
      p.y = (v - 24) * z / 50.0f;
      p.z = z;
      p.r = std::uint8_t(u * 4);
      p.g = std::uint8_t(v * 5);
      p.b = 77;
    }
  return cloud;
}

std::map<VoxelKey, PointT> byVoxel(const Cloud& cloud, float size)
{
  std::map<VoxelKey, PointT> out;
  for (const auto& p : cloud.points)
  {
    const bool inserted = out.emplace(keyOf(p, size), p).second;
    EXPECT_TRUE(inserted) << "two output points in one voxel";
  }
  return out;
}

TEST(VoxelFilter, OnePointPerOccupiedVoxelAtItsCentroidWithTheMeanColour)
{
  const Cloud cloud = makeOrganizedScene();
  const VoxelFilterParams params;  // 0.06 m
  struct Sum
  {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    Eigen::Vector3d rgb = Eigen::Vector3d::Zero();
    int n = 0;
  };
  std::map<VoxelKey, Sum> expected;
  for (const auto& p : cloud.points)
  {
    Sum& s = expected[keyOf(p, params.voxel_size)];
    s.p += p.getVector3fMap().cast<double>();
    s.rgb += Eigen::Vector3d(p.r, p.g, p.b);
    ++s.n;
  }
  Cloud out;
  VoxelFilter(params).filter(cloud, out);
  EXPECT_EQ(out.height, 1u);
  EXPECT_EQ(out.width, out.size());
  const auto got = byVoxel(out, params.voxel_size);
  ASSERT_EQ(got.size(), expected.size());
  for (const auto& [key, sum] : expected)
  {
    ASSERT_TRUE(got.count(key));
    const PointT& q = got.at(key);
    EXPECT_LT((q.getVector3fMap().cast<double>() - sum.p / sum.n).norm(), 1e-5);
    EXPECT_NEAR(q.r, sum.rgb.x() / sum.n, 0.51);
    EXPECT_NEAR(q.g, sum.rgb.y() / sum.n, 0.51);
    EXPECT_NEAR(q.b, sum.rgb.z() / sum.n, 0.51);
  }
}

TEST(VoxelFilter, DensityIsBoundedByTheVoxelSize)
{
  // 100k points on a 1 m x 1 m patch at 2 m: far denser than 6 cm voxels.
  Cloud cloud;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
  for (int i = 0; i < 100000; ++i)
  {
    PointT p;
    p.x = uniform(rng);
    p.y = uniform(rng);
    p.z = 2.0f;
    cloud.push_back(p);
  }
  for (float size : {0.03f, 0.06f, 0.1f})
  {
    VoxelFilterParams params;
    params.voxel_size = size;
    Cloud out;
    VoxelFilter(params).filter(cloud, out);
    const int cells = int(std::ceil(1.0f / size) + 1);
    EXPECT_LE(int(out.size()), cells * cells) << size;
    EXPECT_GE(int(out.size()), int(std::floor(1.0f / size)) * int(std::floor(1.0f / size))) << size;
    // Each output point in a voxel of its own.
    EXPECT_EQ(byVoxel(out, size).size(), out.size());
  }
}

TEST(VoxelFilter, SkipsNanInfAndPointsOutsideTheDepthRange)
{
  Cloud cloud = makeOrganizedScene();
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  cloud.points[0].x = nan;
  cloud.points[1].y = inf;
  cloud.points[2].z = -inf;
  cloud.points[3].x = cloud.points[3].y = cloud.points[3].z = nan;
  cloud.points[4].x = 1e30f;  // finite, but no voxel index fits
  cloud.points[5].z = 0.2f;   // closer than min_depth
  cloud.points[6].z = 12.0f;  // beyond max_depth
  Cloud out;
  VoxelFilter().filter(cloud, out);
  EXPECT_TRUE(out.is_dense);
  for (const auto& p : out.points)
  {
    EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
    EXPECT_GE(p.z, 0.5f);
    EXPECT_LE(p.z, 9.0f);
    EXPECT_LT(std::fabs(p.x), 100.0f);
  }
  Cloud all_nan = cloud;
  for (auto& p : all_nan.points)
    p.z = nan;
  VoxelFilter().filter(all_nan, out);
  EXPECT_TRUE(out.empty());
  VoxelFilter().filter(Cloud(), out);
  EXPECT_TRUE(out.empty());
}

TEST(VoxelFilter, OrganizedAndUnorganizedInputGiveTheSameVoxels)
{
  const Cloud organized = makeOrganizedScene();
  Cloud flat = organized;
  flat.width = std::uint32_t(flat.size());
  flat.height = 1;
  Cloud shuffled = flat;
  std::shuffle(shuffled.points.begin(), shuffled.points.end(), std::mt19937(5));

  Cloud a, b, c;
  const VoxelFilter filter;
  filter.filter(organized, a);
  filter.filter(flat, b);
  filter.filter(shuffled, c);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_EQ(a.points[i].getVector3fMap(), b.points[i].getVector3fMap());
  const auto va = byVoxel(a, 0.06f), vc = byVoxel(c, 0.06f);
  ASSERT_EQ(va.size(), vc.size());
  for (const auto& [key, p] : va)
  {
    ASSERT_TRUE(vc.count(key));
    EXPECT_LT((p.getVector3fMap() - vc.at(key).getVector3fMap()).norm(), 1e-5f);
  }
}

TEST(VoxelFilter, FillsTheImageInTheSamePass)
{
  const Cloud cloud = makeOrganizedScene();
  Cloud out;
  cv::Mat bgr;
  VoxelFilter().filter(cloud, out, &bgr);
  const cv::Mat expected = imageFromOrganizedCloud(cloud);
  ASSERT_EQ(bgr.size(), expected.size());
  EXPECT_EQ(cv::norm(bgr, expected, cv::NORM_INF), 0.0);
  EXPECT_EQ(bgr.at<cv::Vec3b>(3, 10), cv::Vec3b(77, 15, 40));  // b, g, r of pixel (10, 3)

  Cloud flat = cloud;
  flat.width = std::uint32_t(flat.size());
  flat.height = 1;
  VoxelFilter().filter(flat, out, &bgr);
  EXPECT_TRUE(bgr.empty());
}

TEST(VoxelFilter, RejectsInvalidParameters)
{
  VoxelFilterParams p;
  p.voxel_size = 0.0f;
  EXPECT_THROW(VoxelFilter{p}, std::invalid_argument);
  p.voxel_size = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(VoxelFilter{p}, std::invalid_argument);
  p.voxel_size = 0.06f;
  p.min_depth = 5.0f;
  p.max_depth = 1.0f;
  VoxelFilter filter;
  EXPECT_THROW(filter.setParams(p), std::invalid_argument);
  EXPECT_FLOAT_EQ(filter.params().max_depth, 9.0f);  // unchanged
}

TEST(VoxelFilter, SameVoxelsAsPclVoxelGridOnFivePeople)
{
  if (!std::ifstream(kCloudFile).good())
    GTEST_SKIP() << "missing test data file " << kCloudFile;
  const Cloud::Ptr cloud = loadPcdFile(kCloudFile);
  const VoxelFilterParams params;
  Cloud ours, theirs;
  VoxelFilter(params).filter(*cloud, ours);
  pcl::VoxelGrid<PointT> grid;
  grid.setInputCloud(cloud);
  grid.setLeafSize(params.voxel_size, params.voxel_size, params.voxel_size);
  grid.setFilterFieldName("z");
  grid.setFilterLimits(params.min_depth, params.max_depth);
  grid.filter(theirs);
  ASSERT_EQ(ours.size(), theirs.size());
  // Each of our centroids has PCL's within 0.1 mm (looked up in its own and the adjacent voxels:
  // a centroid rounded onto a voxel face may key into the neighbour).
  std::multimap<VoxelKey, Eigen::Vector3f> pcl_points;
  for (const auto& p : theirs.points)
    pcl_points.emplace(keyOf(p, params.voxel_size), p.getVector3fMap());
  int unmatched = 0;
  for (const auto& p : ours.points)
  {
    const auto [x, y, z] = keyOf(p, params.voxel_size);
    bool found = false;
    for (int dx = -1; dx <= 1 && !found; ++dx)
      for (int dy = -1; dy <= 1 && !found; ++dy)
        for (int dz = -1; dz <= 1 && !found; ++dz)
        {
          const auto range = pcl_points.equal_range(VoxelKey(x + dx, y + dy, z + dz));
          for (auto it = range.first; it != range.second && !found; ++it)
            found = (it->second - p.getVector3fMap()).norm() < 1e-4f;
        }
    unmatched += !found;
  }
  EXPECT_EQ(unmatched, 0);
  // A reused filter (its hash table kept from the previous call) gives the same again.
  const VoxelFilter filter(params);
  Cloud first, second;
  filter.filter(*cloud, first);
  filter.filter(*cloud, second);
  ASSERT_EQ(first.size(), second.size());
  for (std::size_t i = 0; i < first.size(); ++i)
    EXPECT_EQ(first.points[i].getVector3fMap(), second.points[i].getVector3fMap());
}
}  // namespace

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
