// Person clusters over the ground plane and PCL's head-based sub-clustering (Munaro et al.):
// clusters close on the floor are merged, a height map over the floor finds the heads, and a
// cluster holding several heads is split among them.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "rgbd_people_tracking/detection/types.h"

namespace rgbd_people_tracking
{
// Coordinates over the floor: height above it, and a position on it along two horizontal axes.
// `lateral` is the floor direction across the sensor's view (PCL's height-map axis: the image's
// x in landscape, y in portrait); `forward` points away from the sensor.
struct GroundFrame
{
  Eigen::Vector3f up = Eigen::Vector3f::UnitY();
  Eigen::Vector3f lateral = Eigen::Vector3f::UnitX();
  Eigen::Vector3f forward = Eigen::Vector3f::UnitZ();
  float sensor_height = 0.0f;

  explicit GroundFrame(const GroundPlane& plane);
  float heightOf(const Eigen::Vector3f& p) const { return up.dot(p) + sensor_height; }
  Eigen::Vector2f floorOf(const Eigen::Vector3f& p) const { return Eigen::Vector2f(lateral.dot(p), forward.dot(p)); }
  Eigen::Vector3f projectToFloor(const Eigen::Vector3f& p) const { return p - up * heightOf(p); }
};

// A point as the sub-clustering sees it.
struct FloorPoint
{
  Eigen::Vector3f position;
  Eigen::Vector2f floor;  // GroundFrame::floorOf(position)
  float height = 0.0f;    // GroundFrame::heightOf(position)
};

// PCL's PersonCluster, with heights measured over the plane rather than along the image's y.
struct PersonCluster
{
  std::vector<int> indices;  // into the FloorPoint array
  float height = 0.0f;       // highest point over the floor
  float lowest = 0.0f;       // lowest point over the floor
  float min_lateral = 0.0f, max_lateral = 0.0f;
  Eigen::Vector3f head_centroid = Eigen::Vector3f::Zero();   // mean of the top eighth of the person
  Eigen::Vector3f bottom = Eigen::Vector3f::Zero();          // head centroid projected onto the floor
  Eigen::Vector3f top = Eigen::Vector3f::Zero();             // `height` above `bottom`
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();          // half way between bottom and top
  Eigen::Vector2f floor_position = Eigen::Vector2f::Zero();  // of `bottom`

  int size() const { return static_cast<int>(indices.size()); }
  float width() const { return max_lateral - min_lateral; }
};

// The cluster of the given points; `indices` must not be empty.
PersonCluster makePersonCluster(const std::vector<FloorPoint>& points, std::vector<int> indices,
                                const GroundFrame& frame);

struct SubclusteringParams
{
  float min_height = 1.3f, max_height = 2.3f;
  float heads_minimum_distance = 0.3f;
  float bin_size = 0.06f;       // height-map bin along the floor (PCL: 0.06 m)
  int min_points = 30;          // a sub-cluster needs more points than this
  float merge_distance = 0.4f;  // clusters whose floor positions are closer are merged (PCL: 0.4 m)
};

// PCL's HeadBasedSubclustering::subcluster: drops clusters taller than max_height, merges those
// close on the floor, keeps those with a height in (min_height, max_height) and splits those with
// more than 1.5 * min_points points and several heads. Clusters given with fewer than min_points
// points (a far person's pieces) take part in the merge; what has fewer after it is dropped.
std::vector<PersonCluster> headBasedSubclustering(const std::vector<FloorPoint>& points,
                                                  const std::vector<std::vector<int>>& clusters,
                                                  const GroundFrame& frame, const SubclusteringParams& params);
}  // namespace rgbd_people_tracking
