// People too close to see whole: a cluster cut by the top border of the image (the head above the
// view) is judged by what is in view - the torso's width and the rounded depth profile of its
// front, standing on the floor or running out of the bottom of the image - instead of by a
// full-body HOG window it cannot have. SPENCER's close-range detector matches a head-and-shoulders
// depth template, which needs the head in view; this check needs only the trunk.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "rgbd_people_tracking/detection/head_based_subclustering.h"
#include "rgbd_people_tracking/detection/types.h"

namespace rgbd_people_tracking
{
constexpr float kHeadHeight = 0.22f;  // m, crown to chin
// Legs: points below kLegsTop over the floor spanning at least kMinLegsWidth across the view (one
// leg is 0.12 m or more; a coat rack's pole 0.02 to 0.04 m as its voxels fall).
constexpr float kLegsTop = 0.6f, kMinLegsWidth = 0.1f;

// How far the points of `indices` below kLegsTop spread along `across` (a unit floor direction
// across the line of sight); 0 without such points.
float legsWidthAcross(const std::vector<FloorPoint>& points, const std::vector<int>& indices,
                      const Eigen::Vector2f& across);

struct TruncatedPersonParams
{
  float voxel_size = 0.06f;
  float max_feet_height = 0.35f;  // "stands on the floor": a point this close to it
  float min_visible_top = 1.05f;  // the part in view must reach this high (the trunk)
  // ... and no higher than where a head out of view can start: the tallest person less a head
  // (kHeadHeight). Higher, the view reaches over any person's head there, so a cluster cut by the
  // top border is taller than a person (a pole, a pillar, a door frame). The detector sets it from
  // its max_height.
  float max_visible_top = 2.3f - kHeadHeight;
  float min_width = 0.22f;  // trunk width across the view (a side view with arms down)
  float max_width = 0.8f;   // shoulders with swinging arms
  // Walls, door frames and cabinets are vertical flat faces (a corner is two): seen from above,
  // nearly all their points lie on one or two lines. A trunk with arms is rounded and changes its
  // outline with height: a smaller share does.
  float max_planar_share = 0.9f;
  // Cut by a side border as well, a wall's end with a door frame's casing (three or four faces)
  // looks less flat: such a cluster needs to be rounder.
  float max_planar_share_at_side = 0.7f;
  float border_margin_px = 2.0f;  // "touches the border": a point's voxel reaches this close to it
};

// What the check found for one cut cluster.
struct TruncatedPerson
{
  std::vector<int> indices;                                  // into the FloorPoint array
  Eigen::Vector2f floor_position = Eigen::Vector2f::Zero();  // GroundFrame floor coordinates
  float top_height = 0.0f;    // highest visible point over the floor (not the person's height)
  float lowest = 0.0f;        // lowest visible point over the floor
  float width = 0.0f;         // median trunk width across the view (m)
  float planar_share = 0.0f;  // of its trunk's points on one or two lines (see params)
  float score = 0.0f;         // 0..1, how person-like the trunk is (width, not planar)
};

// Why a cut cluster is not a truncated person ("" when it is), for tests and debugging.
struct TruncatedPersonVerdict
{
  bool person = false;
  std::string reason;
  TruncatedPerson found;
};

// True when some point of `indices` is within params.border_margin_px of the image's top row.
bool touchesTopBorder(const std::vector<FloorPoint>& points, const std::vector<int>& indices,
                      const CameraIntrinsics& intrinsics, const TruncatedPersonParams& params);

// Judges one Euclidean cluster that touches the top border. A cluster as wide as two people is
// split at its thinnest column first, so each returned verdict is one candidate.
std::vector<TruncatedPersonVerdict> checkTruncatedPeople(const std::vector<FloorPoint>& points,
                                                         const std::vector<int>& cluster,
                                                         const CameraIntrinsics& intrinsics,
                                                         const TruncatedPersonParams& params);

// The evidence (people_detector.h's scale: 0 at the reference threshold, 1 at a typical person)
// of a truncated person's shape score: a clear trunk (score 0.8 and more) counts like a typical
// person, the weakest that passes the check (score 0.2) at 0.
inline float truncatedPersonEvidence(float score)
{
  return (score - 0.2f) / 0.6f;
}
}  // namespace rgbd_people_tracking
