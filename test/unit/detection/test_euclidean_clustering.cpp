// Grid Euclidean clustering gives pcl::EuclideanClusterExtraction's clusters.
#include <gtest/gtest.h>

#include <algorithm>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <random>

#include "rgbd_people_tracking/detection/euclidean_clustering.h"

using namespace rgbd_people_tracking;

namespace
{
std::vector<std::vector<int>> pclClusters(const std::vector<Eigen::Vector3f>& points, float tolerance, int min_size,
                                          int max_size)
{
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& p : points)
    cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(cloud);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> extraction;
  extraction.setClusterTolerance(tolerance);
  extraction.setMinClusterSize(min_size);
  extraction.setMaxClusterSize(max_size);
  extraction.setSearchMethod(tree);
  extraction.setInputCloud(cloud);
  std::vector<pcl::PointIndices> found;
  extraction.extract(found);
  std::vector<std::vector<int>> out;
  for (const auto& c : found)
  {
    std::vector<int> indices(c.indices.begin(), c.indices.end());
    std::sort(indices.begin(), indices.end());
    out.push_back(indices);
  }
  return out;
}

std::vector<std::vector<int>> sorted(std::vector<std::vector<int>> clusters)
{
  std::sort(clusters.begin(), clusters.end());
  return clusters;
}

// Blobs of points of various sizes and spreads, and isolated noise.
std::vector<Eigen::Vector3f> blobs(unsigned seed, float scale = 1.0f)
{
  std::mt19937 rng(seed);
  std::normal_distribution<float> spread(0.0f, 1.0f);
  std::uniform_real_distribution<float> uniform(-3.0f, 3.0f);
  std::vector<Eigen::Vector3f> points;
  for (int b = 0; b < 12; ++b)
  {
    const Eigen::Vector3f centre(uniform(rng), uniform(rng), 5.0f + uniform(rng));
    const float sigma = 0.05f + 0.02f * (b % 5);
    for (int i = 0; i < 20 + 40 * (b % 4); ++i)
      points.push_back(scale * (centre + sigma * Eigen::Vector3f(spread(rng), spread(rng), spread(rng))));
  }
  for (int i = 0; i < 200; ++i)
    points.push_back(scale * Eigen::Vector3f(uniform(rng), uniform(rng), 5 + uniform(rng)));
  return points;
}

TEST(EuclideanClustering, SameClustersAsPcl)
{
  for (unsigned seed = 1; seed <= 5; ++seed)
  {
    const auto points = blobs(seed);
    for (float tolerance : {0.05f, 0.12f, 0.3f})
    {
      const auto ours = euclideanClusters(points, tolerance, 1, 100000);
      EXPECT_EQ(sorted(ours), sorted(pclClusters(points, tolerance, 1, 100000)))
          << "seed " << seed << " tolerance " << tolerance;
      std::size_t total = 0;
      for (const auto& c : ours)
        total += c.size();
      EXPECT_EQ(total, points.size());  // with min_size 1 every point is in a cluster
    }
  }
}

TEST(EuclideanClustering, LatticesWithGapsLinkAcrossEveryKindOfCellBoundary)
{
  // Points 0.08 m apart, so that neighbours along an axis and across a square's diagonal (0.113 m)
  // are within the 0.12 m tolerance, with most of them missing: clusters of every shape, whose
  // links cross cell boundaries in every direction, at the grid's faces too.
  for (unsigned seed = 1; seed <= 3; ++seed)
  {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
    std::vector<Eigen::Vector3f> points;
    for (int z = 0; z < 14; ++z)
      for (int y = 0; y < 12; ++y)
        for (int x = 0; x < 16; ++x)
          if (uniform(rng) > 0.75f)
            points.push_back(0.08f * Eigen::Vector3f(x, y, z) +
                             0.004f * Eigen::Vector3f(uniform(rng), uniform(rng), uniform(rng)));
    const auto ours = euclideanClusters(points, 0.12f, 1, 100000);
    EXPECT_GT(ours.size(), 10u);
    EXPECT_EQ(sorted(ours), sorted(pclClusters(points, 0.12f, 1, 100000))) << "seed " << seed;
  }
}

TEST(EuclideanClustering, SizeLimitsAndLargestFirst)
{
  const auto points = blobs(7);
  const auto ours = euclideanClusters(points, 0.12f, 30, 100);
  EXPECT_EQ(sorted(ours), sorted(pclClusters(points, 0.12f, 30, 100)));
  ASSERT_FALSE(ours.empty());
  for (std::size_t i = 0; i < ours.size(); ++i)
  {
    EXPECT_GE(ours[i].size(), 30u);
    EXPECT_LE(ours[i].size(), 100u);
    if (i > 0)
    {
      EXPECT_GE(ours[i - 1].size(), ours[i].size());
    }
    EXPECT_TRUE(std::is_sorted(ours[i].begin(), ours[i].end()));
  }
}

TEST(EuclideanClustering, SparseCloudsOverHugeExtentsUseTheHashedGrid)
{
  // Kilometres apart: the grid of 12 cm cells would have more cell numbers than the sort takes.
  const auto points = blobs(3, 400.0f);
  std::vector<Eigen::Vector3f> spread = blobs(3);
  for (const auto& p : points)
    spread.push_back(p);
  spread.push_back(Eigen::Vector3f(5000, -5000, 3000));
  const auto ours = euclideanClusters(spread, 0.12f, 1, 100000);
  EXPECT_EQ(sorted(ours), sorted(pclClusters(spread, 0.12f, 1, 100000)));
}

TEST(EuclideanClustering, DegenerateInput)
{
  EXPECT_TRUE(euclideanClusters({}, 0.1f, 1, 10).empty());
  EXPECT_TRUE(euclideanClusters({Eigen::Vector3f(1, 2, 3)}, 0.0f, 1, 10).empty());
  const auto one = euclideanClusters({Eigen::Vector3f(1, 2, 3), Eigen::Vector3f(1, 2, 3)}, 0.1f, 1, 10);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].size(), 2u);
}
}  // namespace

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
