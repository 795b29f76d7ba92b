// Euclidean clustering on a uniform grid: the clusters of pcl::EuclideanClusterExtraction
// (points closer than the tolerance are connected) without building a kd-tree.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace rgbd_people_tracking
{
// Grid cells are `tolerance` wide, so a point's neighbours lie in its own and the 26 adjacent
// cells; the distance test is exact. Clusters with fewer than min_size or more than max_size
// points are dropped; the rest come out largest first (as PCL orders them), each with its
// point indices in ascending order.
std::vector<std::vector<int>> euclideanClusters(const std::vector<Eigen::Vector3f>& points, float tolerance,
                                                int min_size, int max_size);
}  // namespace rgbd_people_tracking
