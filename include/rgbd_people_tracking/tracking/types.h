// Plain data types of the ROS-free tracking core. Positions are on the floor of the fixed frame
// (x, y; z up), time is seconds (double).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "rgbd_people_tracking/common/image_box.h"

namespace rgbd_people_tracking
{
struct TrackerDetection
{
  double stamp = 0.0;                                  // sensor stamp, s
  std::string sensor_frame;                            // which sensor saw it
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // floor point in the fixed frame, m
  double height = 0.0;                                 // m
  double distance = 0.0;                               // from the sensor, m
  double confidence = 0.0;                             // detector (HOG) score, on its classifier's scale
  double evidence = 0.0;                               // classifier-independent score: 0 at the classifier's
                                                       // reference threshold, 1 at a typical person
  std::vector<float> color_histogram;                  // normalized, any length (same for all detections)
  ImageBox box;                                        // in that sensor's RGB image
  bool fully_visible = true;
  bool truncated = false;  // head above the image: `height` is the visible top
};

enum class TrackState
{
  New = 0,       // not yet confirmed
  Visible = 1,   // associated recently
  Occluded = 2,  // predicted only
};

struct TrackOutput
{
  int id = 0;
  TrackState state = TrackState::New;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Identity();  // over (x, y, vx, vy)
  double height = 0.0;
  double age = 0.0;                   // s since creation
  double time_since_detection = 0.0;  // s
  double confidence = 0.0;            // of the last associated detection
  bool has_box = false;               // associated in the last processed frame
  bool truncated = false;             // the last associated detection was truncated (head out of view)
  std::string sensor_frame;           // of the box
  ImageBox box;
};
}  // namespace rgbd_people_tracking
