#include "rgbd_people_tracking/ros/message_conversions.h"

#include <algorithm>
#include <cmath>

#include "rgbd_people_tracking/detection/people_detector.h"

namespace rgbd_people_tracking
{
namespace
{
geometry_msgs::Point toPoint(const Eigen::Vector3d& p)
{
  geometry_msgs::Point out;
  out.x = p.x();
  out.y = p.y();
  out.z = p.z();
  return out;
}

sensor_msgs::RegionOfInterest toRoi(const ImageBox& box)
{
  sensor_msgs::RegionOfInterest roi;
  roi.x_offset = std::max(0, box.x);
  roi.y_offset = std::max(0, box.y);
  roi.width = std::max(0, box.width);
  roi.height = std::max(0, box.height);
  return roi;
}

// From a row-major 3x3 camera matrix (CameraInfo.K, DetectionArray.intrinsics).
template <typename Matrix>
CameraIntrinsics intrinsicsFromMatrix(const Matrix& K, uint32_t width, uint32_t height)
{
  CameraIntrinsics k;
  k.fx = K[0];
  k.cx = K[2];
  k.fy = K[4];
  k.cy = K[5];
  k.width = static_cast<int>(width);
  k.height = static_cast<int>(height);
  return k;
}
}  // namespace

CameraIntrinsics intrinsicsFromCameraInfo(const sensor_msgs::CameraInfo& info)
{
  return intrinsicsFromMatrix(info.K, info.width, info.height);
}

GroundPlane groundPlaneFromMsg(const GroundPlaneStamped& msg)
{
  return GroundPlane(
      Eigen::Vector4f(msg.coefficients[0], msg.coefficients[1], msg.coefficients[2], msg.coefficients[3]));
}

GroundPlane groundPlaneFromTransform(const Eigen::Isometry3d& sensor_from_base)
{
  // The plane z = 0 of the base: normal (0, 0, 1) through the base origin, moved into the sensor.
  const Eigen::Vector3d normal = sensor_from_base.linear() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d point = sensor_from_base.translation();
  return GroundPlane(Eigen::Vector4f(normal.x(), normal.y(), normal.z(), -normal.dot(point)));
}

DetectionArray makeDetectionArray(const std::vector<PersonDetection>& people, const std_msgs::Header& sensor_header,
                                  const std::string& fixed_frame, const Eigen::Isometry3d& fixed_from_sensor,
                                  const CameraIntrinsics& intrinsics, const GroundPlane& ground)
{
  DetectionArray array;
  array.header.stamp = sensor_header.stamp;
  array.header.frame_id = fixed_frame;
  array.sensor_frame = sensor_header.frame_id;
  array.intrinsics = {intrinsics.fx, 0, intrinsics.cx, 0, intrinsics.fy, intrinsics.cy, 0, 0, 1};
  array.image_width = static_cast<uint32_t>(std::max(0, intrinsics.width));
  array.image_height = static_cast<uint32_t>(std::max(0, intrinsics.height));
  for (int i = 0; i < 4; ++i)
    array.ground_plane[i] = ground.coefficients[i];
  array.detections.reserve(people.size());
  for (const PersonDetection& person : people)
  {
    Detection d;
    d.sensor_frame = sensor_header.frame_id;
    d.stamp = sensor_header.stamp;
    d.centroid = toPoint(fixed_from_sensor * person.centroid.cast<double>());
    d.top = toPoint(fixed_from_sensor * person.top.cast<double>());
    d.bottom = toPoint(fixed_from_sensor * person.bottom.cast<double>());
    d.distance = person.distance;
    d.height = person.height;
    d.box = toRoi(person.box);
    d.confidence = person.confidence;
    d.evidence = person.evidence;
    d.fully_visible = person.fully_visible;
    d.truncated = person.truncated;
    d.histogram_bins_per_channel = static_cast<uint8_t>(person.histogram_bins_per_channel);
    d.color_histogram = person.color_histogram;
    array.detections.push_back(std::move(d));
  }
  return array;
}

std::vector<TrackerDetection> trackerDetectionsFromMsg(const DetectionArray& array)
{
  std::vector<TrackerDetection> out;
  out.reserve(array.detections.size());
  for (const Detection& d : array.detections)
  {
    TrackerDetection t;
    t.stamp = d.stamp.isZero() ? array.header.stamp.toSec() : d.stamp.toSec();
    t.sensor_frame = d.sensor_frame.empty() ? array.sensor_frame : d.sensor_frame;
    t.position = Eigen::Vector2d(d.bottom.x, d.bottom.y);
    t.height = d.height;
    t.distance = d.distance;
    t.confidence = d.confidence;
    t.evidence = d.evidence;
    t.color_histogram = d.color_histogram;
    t.box = ImageBox{static_cast<int>(d.box.x_offset), static_cast<int>(d.box.y_offset), static_cast<int>(d.box.width),
                     static_cast<int>(d.box.height)};
    t.fully_visible = d.fully_visible;
    t.truncated = d.truncated;
    out.push_back(std::move(t));
  }
  return out;
}

Track trackToMsg(const TrackOutput& track)
{
  Track msg;
  msg.id = static_cast<uint32_t>(track.id);
  msg.state = static_cast<uint8_t>(track.state);
  msg.position.x = track.position.x();
  msg.position.y = track.position.y();
  msg.position.z = 0.0;
  msg.velocity.x = track.velocity.x();
  msg.velocity.y = track.velocity.y();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      msg.covariance[4 * r + c] = track.covariance(r, c);
  msg.height = track.height;
  msg.age = track.age;
  msg.time_since_detection = track.time_since_detection;
  msg.confidence = track.confidence;
  msg.has_box = track.has_box;
  msg.truncated = track.truncated;
  msg.sensor_frame = track.sensor_frame;
  msg.box = toRoi(track.box);
  return msg;
}

ImageBox projectPersonBox(const Eigen::Vector2d& floor_position, double height,
                          const Eigen::Isometry3d& sensor_from_fixed, const CameraIntrinsics& k)
{
  const Eigen::Vector3d foot = sensor_from_fixed * Eigen::Vector3d(floor_position.x(), floor_position.y(), 0.0);
  const Eigen::Vector3d head = sensor_from_fixed * Eigen::Vector3d(floor_position.x(), floor_position.y(), height);
  if (foot.z() < 0.3 || head.z() < 0.3)
    return ImageBox();
  const Eigen::Vector2d foot_px(k.fx * foot.x() / foot.z() + k.cx, k.fy * foot.y() / foot.z() + k.cy);
  const Eigen::Vector2d head_px(k.fx * head.x() / head.z() + k.cx, k.fy * head.y() / head.z() + k.cy);
  const Eigen::Vector2d axis = foot_px - head_px;
  const double length = axis.norm(), breadth = kSeenWholeWidthToHeight * length;
  const Eigen::Vector2d centre = 0.5 * (foot_px + head_px);
  // Upright in the image (landscape) or lying sideways (a sensor mounted in portrait).
  const bool upright = std::abs(axis.y()) >= std::abs(axis.x());
  const double w = upright ? breadth : length, h = upright ? length : breadth;
  if (centre.x() < 0 || centre.y() < 0 || centre.x() >= k.width || centre.y() >= k.height)
    return ImageBox();
  const int x0 = std::max(0, int(std::lround(centre.x() - w / 2))),
            y0 = std::max(0, int(std::lround(centre.y() - h / 2)));
  const int x1 = std::min(k.width, int(std::lround(centre.x() + w / 2)));
  const int y1 = std::min(k.height, int(std::lround(centre.y() + h / 2)));
  return x1 > x0 && y1 > y0 ? ImageBox{x0, y0, x1 - x0, y1 - y0} : ImageBox();
}

namespace
{
struct SeenPerson
{
  ImageBox box;
  double depth;  // of the floor point along the optical axis (m)
};

// The rule of kHiddenShare (message_conversions.h): someone seen nearer by more than
// kOccluderMinDepthGap covers at least kHiddenShare of `box`.
bool hiddenBehind(const ImageBox& box, double depth, const std::vector<SeenPerson>& seen)
{
  return std::any_of(seen.begin(), seen.end(),
                     [&](const SeenPerson& s)
                     { return s.depth < depth - kOccluderMinDepthGap && coveredShare(box, s.box) >= kHiddenShare; });
}
}  // namespace

TrackArray tracksAfterFrame(const std::vector<TrackOutput>& tracks, const DetectionArray& frame,
                            const Eigen::Isometry3d* sensor_from_fixed, double predicted_box_timeout, BoxesShown* shown)
{
  std_msgs::Header header;
  header.stamp = frame.header.stamp;
  header.frame_id = frame.header.frame_id;
  TrackArray out = trackArrayToMsg(tracks, header);
  const CameraIntrinsics k = intrinsicsFromMatrix(frame.intrinsics, frame.image_width, frame.image_height);
  for (Track& t : out.tracks)
    t.has_box = t.has_box && t.sensor_frame == frame.sensor_frame;
  std::set<uint32_t> shown_before;  // this sensor's, from its last frame
  if (shown)
    shown_before.swap((*shown)[frame.sensor_frame]);
  if (sensor_from_fixed && k.fx > 0.0)
  {
    auto depth = [&](const Track& t)
    { return (*sensor_from_fixed * Eigen::Vector3d(t.position.x, t.position.y, 0.0)).z(); };
    std::vector<SeenPerson> seen;  // in this frame's detections: they may stand in front of the others
    for (const Track& t : out.tracks)
      if (t.has_box)
        seen.push_back(
            {ImageBox{int(t.box.x_offset), int(t.box.y_offset), int(t.box.width), int(t.box.height)}, depth(t)});
    auto stillHidden = [&](const Track& t, const ImageBox& box)
    {
      const double z = depth(t);
      const double seen_for = t.age - t.time_since_detection;  // from its start to its last detection
      return shown_before.count(t.id) && seen_for >= predicted_box_timeout && z <= kHiddenMaxDepth &&
             hiddenBehind(box, z, seen);
    };
    for (Track& t : out.tracks)
    {
      if (t.has_box || t.state == Track::NEW)
        continue;
      const ImageBox box = projectPersonBox(Eigen::Vector2d(t.position.x, t.position.y),
                                            t.height > 0.5f ? t.height : 1.7, *sensor_from_fixed, k);
      if (box.empty() || (t.time_since_detection > predicted_box_timeout && !stillHidden(t, box)))
        continue;
      t.has_box = true;
      t.box_predicted = true;
      t.sensor_frame = frame.sensor_frame;
      t.box = toRoi(box);
    }
  }
  if (shown)
  {
    std::set<uint32_t>& now_shown = (*shown)[frame.sensor_frame];
    for (const Track& t : out.tracks)
      if (t.has_box)
        now_shown.insert(t.id);
  }
  return out;
}

TrackArray trackArrayToMsg(const std::vector<TrackOutput>& tracks, const std_msgs::Header& header)
{
  TrackArray array;
  array.header = header;
  array.tracks.reserve(tracks.size());
  for (const TrackOutput& t : tracks)
    array.tracks.push_back(trackToMsg(t));
  return array;
}
geometry_msgs::PoseArray confirmedTrackPoses(const TrackArray& tracks)
{
  geometry_msgs::PoseArray poses;
  poses.header = tracks.header;
  for (const Track& t : tracks.tracks)
  {
    if (t.state == Track::NEW)
      continue;
    geometry_msgs::Pose pose;
    pose.position = t.position;
    pose.orientation.w = 1.0;
    if (std::hypot(t.velocity.x, t.velocity.y) >= kMinSpeedForHeading)
    {
      const double yaw = std::atan2(t.velocity.y, t.velocity.x);
      pose.orientation.z = std::sin(yaw / 2);
      pose.orientation.w = std::cos(yaw / 2);
    }
    poses.poses.push_back(pose);
  }
  return poses;
}
}  // namespace rgbd_people_tracking
