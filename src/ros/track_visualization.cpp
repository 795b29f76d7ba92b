#include "rgbd_people_tracking/ros/track_visualization.h"

#include <cmath>
#include <functional>
#include <opencv2/imgproc.hpp>
#include <set>

namespace rgbd_people_tracking
{
std_msgs::ColorRGBA colorForId(uint32_t id)
{
  // Golden-ratio hue steps keep consecutive ids far apart on the colour wheel.
  const double hue = std::fmod(id * 0.618033988749895, 1.0) * 6.0;
  const double x = 1.0 - std::abs(std::fmod(hue, 2.0) - 1.0);
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(hue))
  {
    case 0:
      r = 1;
      g = x;
      break;
    case 1:
      r = x;
      g = 1;
      break;
    case 2:
      g = 1;
      b = x;
      break;
    case 3:
      g = x;
      b = 1;
      break;
    case 4:
      r = x;
      b = 1;
      break;
    default:
      r = 1;
      b = x;
      break;
  }
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = 1.0;
  return c;
}

void TrackTrails::update(const TrackArray& tracks)
{
  std::set<uint32_t> alive;
  for (const Track& t : tracks.tracks)
  {
    alive.insert(t.id);
    auto& trail = trails_[t.id];
    trail.push_back(t.position);
    while (trail.size() > max_length_)
      trail.pop_front();
  }
  for (auto it = trails_.begin(); it != trails_.end();)
    it = alive.count(it->first) ? std::next(it) : trails_.erase(it);
}

visualization_msgs::MarkerArray makeTrackMarkers(const TrackArray& tracks, const TrackTrails& trails)
{
  visualization_msgs::MarkerArray out;
  visualization_msgs::Marker clear;
  clear.header = tracks.header;
  clear.action = visualization_msgs::Marker::DELETEALL;
  out.markers.push_back(clear);
  for (const Track& t : tracks.tracks)
  {
    const std_msgs::ColorRGBA color = colorForId(t.id);
    visualization_msgs::Marker body;
    body.header = tracks.header;
    body.ns = "people";
    body.id = static_cast<int>(t.id);
    body.type = visualization_msgs::Marker::CYLINDER;
    body.action = visualization_msgs::Marker::ADD;
    const double height = t.height > 0.5f ? t.height : 1.7;
    body.pose.position.x = t.position.x;
    body.pose.position.y = t.position.y;
    body.pose.position.z = height / 2.0;
    body.pose.orientation.w = 1.0;
    body.scale.x = body.scale.y = 0.4;
    body.scale.z = height;
    body.color = color;
    body.color.a = t.state == Track::OCCLUDED ? 0.35 : (t.state == Track::NEW ? 0.6 : 0.9);
    out.markers.push_back(body);

    visualization_msgs::Marker label = body;
    label.ns = "ids";
    label.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
    label.text = std::to_string(t.id);
    label.pose.position.z = height + 0.25;
    label.scale.x = label.scale.y = 0.0;
    label.scale.z = 0.3;
    label.color.a = 1.0;
    out.markers.push_back(label);

    const auto trail = trails.trails().find(t.id);
    if (trail != trails.trails().end() && trail->second.size() > 1)
    {
      visualization_msgs::Marker line;
      line.header = tracks.header;
      line.ns = "trails";
      line.id = static_cast<int>(t.id);
      line.type = visualization_msgs::Marker::LINE_STRIP;
      line.action = visualization_msgs::Marker::ADD;
      line.pose.orientation.w = 1.0;
      line.scale.x = 0.05;
      line.color = color;
      line.points.assign(trail->second.begin(), trail->second.end());
      out.markers.push_back(line);
    }
  }
  return out;
}

void drawTracks(cv::Mat& bgr, const TrackArray& tracks, const std::string& image_frame)
{
  for (const Track& t : tracks.tracks)
  {
    if (!t.has_box || t.sensor_frame != image_frame || t.box.width == 0 || t.box.height == 0)
      continue;
    const std_msgs::ColorRGBA c = colorForId(t.id);
    const cv::Scalar color(255 * c.b, 255 * c.g, 255 * c.r);
    const int thickness = t.box_predicted || t.state == Track::OCCLUDED ? 1 : 3;
    const cv::Rect box(t.box.x_offset, t.box.y_offset, t.box.width, t.box.height);
    cv::rectangle(bgr, box, color, thickness);
    cv::putText(bgr, std::to_string(t.id), cv::Point(box.x + 2, std::max(12, box.y - 4)), cv::FONT_HERSHEY_SIMPLEX, 0.6,
                color, 2);
  }
}
}  // namespace rgbd_people_tracking
