// What the tracker shows people: rviz markers (a cylinder, an id and a trail per person, one
// colour per id) and the RGB image with a box per track (thick = visible, thin = occluded).
#pragma once

#include <map>
#include <deque>
#include <opencv2/core.hpp>
#include <std_msgs/ColorRGBA.h>
#include <visualization_msgs/MarkerArray.h>

#include "rgbd_people_tracking/TrackArray.h"
#include "rgbd_people_tracking/detection/types.h"

namespace rgbd_people_tracking
{
// A stable, well-spread colour for a track id (the same in rviz and in the image).
std_msgs::ColorRGBA colorForId(uint32_t id);

// Recent positions per track id, for the trails.
class TrackTrails
{
public:
  explicit TrackTrails(size_t max_length = 60) : max_length_(max_length) {}
  void update(const TrackArray& tracks);  // appends positions, forgets ids no longer tracked
  void clear() { trails_.clear(); }
  const std::map<uint32_t, std::deque<geometry_msgs::Point>>& trails() const { return trails_; }

private:
  size_t max_length_;
  std::map<uint32_t, std::deque<geometry_msgs::Point>> trails_;
};

visualization_msgs::MarkerArray makeTrackMarkers(const TrackArray& tracks, const TrackTrails& trails);

// Draws each track that has a box in this image: thick when detected, thin when predicted or occluded.
void drawTracks(cv::Mat& bgr, const TrackArray& tracks, const std::string& image_frame);
}  // namespace rgbd_people_tracking
