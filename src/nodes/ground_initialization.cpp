// ground_initialization: finds the floor for one sensor and publishes it latched on
// ~output (e.g. /camera/ground_initialization/output), optionally saving it; then exits, or with
// ~keep_alive stays up to correct it.
//
// ~mode: auto (default: file if ~input_file, else tf if the base frame is linked to the camera,
//        else click when a display is available, else estimate), click, estimate, tf, file.
// ~input_file / ~output_file: yaml `ground_plane: [a, b, c, d]`; the output is written atomically
//        and never through a symbolic link (common/atomic_file.h).
// ~sensor_height: prior for estimate (m above the floor, < 0 unknown: then taken from tf when
//        ~base_frame is linked to the camera). Estimated planes farther than ~max_height_error
//        (default 0.5 m) from it are refused, and so is a plane with fewer than ~min_floor_points
//        (default 500, of the cloud subsampled to 20000) or less than half the points of the best
//        level plane in view: with no floor in view the node says so, and where the plane it did
//        see lies (a table top, a seat), and never publishes that plane.
// ~up_axis: the sensor's up direction in its optical frame for estimate: -y (default, landscape),
//        x or -x (portrait), ...   ~max_tilt_deg: allowed tilt of the floor from it (default 30).
// No floor in view (a shiny floor that returns no depth, a view full of furniture): estimate then
//        publishes the prior plane, with source "prior ...", only when the prior fixes the whole
//        plane, not just its height: the floor of ~base_frame from tf when the base frame is linked
//        to the camera (the mount's tilt included), else, when ~up_axis is set explicitly and
//        ~sensor_height is given, the plane ~sensor_height below the sensor square to ~up_axis (the
//        user states the sensor is mounted level; an unknown tilt of a few degrees moves the floor
//        by ~sensor_height * tan(tilt) per metre of range, so a height alone is not published).
//        Otherwise it publishes nothing, says what it is missing, and with ~keep_alive retries
//        every 5 s. With ~keep_alive a prior plane is replaced by an estimate once the floor comes
//        into view, and ~reestimate never replaces an estimated plane by the prior.
// ~base_frame: for tf (default base_link).
// ~floor_frame: for a fixed camera (tracking.launch fixed_camera:=true): each plane found is also
//        published as a static tf floor_frame -> camera frame: z up out of the floor, the origin on
//        the floor under the camera, x the camera's view direction along the floor. Detections and
//        tracks in that frame are then floor positions with z up. The node then stays up (the
//        static transform lives as long as its publisher). Empty (default): no transform.
// ~fixed_frame: the detector's fixed frame; once a plane is found, an error says so when that
//        frame's z = 0 plane is not the floor (e.g. the camera's own optical frame).
// ~keep_alive (default false): stay up, re-publish the plane every ~republish_period s (default 5;
//        0: never) so a wrong plane someone else published on the topic does not stick, keep
//        trying when no plane could be found, and offer the std_srvs/Trigger services
//        ~reestimate (estimate again from the next cloud; the old plane stays on failure) and
//        ~republish. Without it the node exits once ~wait_for_subscribers subscribers have connected.
#include <opencv2/highgui.hpp>
#include <opencv2/imgproc.hpp>
#include <pcl_conversions/pcl_conversions.h>
#include <pcl_ros/point_cloud.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <vector>

#include "rgbd_people_tracking/GroundPlaneStamped.h"
#include "rgbd_people_tracking/detection/ground_plane_estimator.h"
#include "rgbd_people_tracking/detection/people_detector.h"
#include "rgbd_people_tracking/ros/cloud_types.h"
#include "rgbd_people_tracking/ros/input_guard.h"
#include "rgbd_people_tracking/ros/message_conversions.h"
#include "rgbd_people_tracking/ros/param_reader.h"
#include "rgbd_people_tracking/ros/parameters.h"

using namespace rgbd_people_tracking;

namespace
{
RosCloudConstPtr waitForCloud(ros::NodeHandle& nh)
{
  // Read as a sensor_msgs/PointCloud2 and checked before the conversion reads its buffer.
  InputGuard guard(ros::this_node::getName(), loadMaxCloudPoints(ParamReader(ros::NodeHandle("~"))));
  ros::CallbackQueue queue;
  ros::NodeHandle wait_nh(nh);
  wait_nh.setCallbackQueue(&queue);
  RosCloudConstPtr cloud;
  const std::string topic = nh.resolveName("depth_registered/points");
  const boost::function<void(const ros::MessageEvent<const sensor_msgs::PointCloud2>&)> receive =
      [&](const ros::MessageEvent<const sensor_msgs::PointCloud2>& event)
  {
    if (cloud || !guard.accept(*event.getConstMessage(), topic, event.getPublisherName()))
      return;
    RosCloudPtr converted(new Cloud);
    pcl::fromROSMsg(*event.getConstMessage(), *converted);
    if (converted->isOrganized() && !converted->empty())
      cloud = converted;
    else
      ROS_WARN("ground_initialization: the cloud on %s from %s is empty or not organized; waiting for another",
               topic.c_str(), event.getPublisherName().c_str());
  };
  const ros::Subscriber subscriber = wait_nh.subscribe<sensor_msgs::PointCloud2>(topic, 1, receive);
  ros::WallTime waiting_since = ros::WallTime::now();
  while (ros::ok() && !cloud)
  {
    queue.callAvailable(ros::WallDuration(0.1));
    if (!cloud && (ros::WallTime::now() - waiting_since).toSec() > 5.0)
    {
      ROS_WARN("ground_initialization: waiting for an organized cloud on %s", topic.c_str());
      waiting_since = ros::WallTime::now();
    }
  }
  return cloud;
}

struct ClickState
{
  std::vector<cv::Point> clicks;
};

void onMouse(int event, int x, int y, int, void* data)
{
  if (event == cv::EVENT_LBUTTONDOWN)
    static_cast<ClickState*>(data)->clicks.emplace_back(x, y);
}

// The finite point nearest to pixel (u, v) within a few pixels.
bool pointNear(const Cloud& cloud, int u, int v, Eigen::Vector3f& out)
{
  for (int r = 0; r <= 6; ++r)
    for (int dv = -r; dv <= r; ++dv)
      for (int du = -r; du <= r; ++du)
      {
        const int x = u + du, y = v + dv;
        if (x < 0 || y < 0 || x >= int(cloud.width) || y >= int(cloud.height))
          continue;
        const PointT& p = cloud.at(x, y);
        if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
        {
          out = p.getVector3fMap();
          return true;
        }
      }
  return false;
}

bool clickPlane(const Cloud& cloud, GroundPlane& plane)
{
  cv::Mat image = imageFromOrganizedCloud(cloud);
  ClickState state;
  const std::string window = "Click three points on the floor (Esc cancels)";
  cv::namedWindow(window);
  cv::setMouseCallback(window, onMouse, &state);
  std::vector<Eigen::Vector3f> points;
  while (ros::ok() && points.size() < 3)
  {
    cv::Mat shown = image.clone();
    for (const cv::Point& c : state.clicks)
      cv::circle(shown, c, 5, cv::Scalar(0, 0, 255), 2);
    cv::imshow(window, shown);
    if (cv::waitKey(30) == 27)
      return false;
    while (state.clicks.size() > points.size())
    {
      Eigen::Vector3f p;
      if (pointNear(cloud, state.clicks[points.size()].x, state.clicks[points.size()].y, p))
        points.push_back(p);
      else
      {
        ROS_WARN("ground_initialization: no depth at that pixel; click another floor point");
        state.clicks.erase(state.clicks.begin() + points.size());
      }
    }
  }
  cv::destroyWindow(window);
  return points.size() == 3 && GroundPlaneEstimator::fromThreePoints(points[0], points[1], points[2], plane);
}

constexpr double kMinFloorShareOfBestPlane = 0.5;

std::string planeText(const GroundPlane& plane)
{
  std::ostringstream text;
  text.precision(5);
  text << std::fixed << "[" << plane.coefficients[0] << " " << plane.coefficients[1] << " " << plane.coefficients[2]
       << " " << plane.coefficients[3] << "]";
  return text.str();
}

// A plane and where it came from; empty source: none yet.
struct FoundPlane
{
  GroundPlane plane;
  std::string frame_id, source;
};

class GroundInitialization
{
public:
  GroundInitialization(ros::NodeHandle nh, ros::NodeHandle pnh);

  // Obtains the plane by ~mode (see the top of the file); false with the reason logged.
  bool initialize();
  void publish();
  // With a floor frame too: the static transform lives as long as this node.
  bool keepAlive() const { return keep_alive_ || !floor_frame_.empty(); }
  void stayUp();
  int exitWhenDelivered();

private:
  struct FloorPrior
  {
    float height = -1.0f;  // of the sensor over the floor (m); < 0 unknown
    FoundPlane plane;      // the whole plane when the prior fixes it (source empty: it does not)
  };
  // Estimates the floor; with no floor in view, the prior plane if there is one (see the top), and
  // why no floor was found in *no_floor (else empty).
  bool estimate(const Cloud& cloud, FoundPlane& found, std::string* no_floor);
  FloorPrior floorPrior(const std::string& camera_frame, const ros::Time& stamp);
  bool estimateReplacingPrior();
  bool reestimate(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response);
  bool republish(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response);
  void accept(const FoundPlane& found);
  void publishFloorFrame(const FoundPlane& found);
  void checkFixedFrame(const FoundPlane& found);
  FoundPlane currentPlane();

  ros::NodeHandle nh_, pnh_;
  std::string mode_, input_file_, output_file_, base_frame_, floor_frame_, fixed_frame_;
  bool keep_alive_ = false;
  bool up_axis_given_ = false;
  int wait_for_subscribers_ = 1;
  int min_floor_points_ = 500;
  double sensor_height_ = -1.0;
  GroundPlaneEstimatorParams estimator_params_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  ros::Publisher pub_;
  std::unique_ptr<tf2_ros::StaticTransformBroadcaster> floor_broadcaster_;
  std::mutex mutex_;
  FoundPlane current_;
};

GroundInitialization::GroundInitialization(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh), pnh_(pnh), tf_listener_(tf_buffer_)
{
  const ParamReader params(pnh_);
  mode_ = params.getString("mode", "auto");
  input_file_ = params.getString("input_file", "");
  output_file_ = params.getString("output_file", "");
  base_frame_ = params.getString("base_frame", "base_link");
  floor_frame_ = params.getString("floor_frame", "");
  fixed_frame_ = params.getString("fixed_frame", "");
  if (!floor_frame_.empty())
    floor_broadcaster_ = std::make_unique<tf2_ros::StaticTransformBroadcaster>();
  keep_alive_ = params.getBool("keep_alive", false);
  wait_for_subscribers_ = params.getInt("wait_for_subscribers", 1, 0, 1000);
  min_floor_points_ = params.getInt("min_floor_points", min_floor_points_, 3, 10000000);
  sensor_height_ = params.getDouble("sensor_height", -1.0, -1.0, 20.0);
  estimator_params_.max_height_error =
      params.getDouble("max_height_error", estimator_params_.max_height_error, 0.01, 5.0);
  estimator_params_.max_tilt_deg = params.getDouble("max_tilt_deg", estimator_params_.max_tilt_deg, 1.0, 89.0);
  up_axis_given_ = pnh_.hasParam("up_axis");
  const std::string up_axis = params.getString("up_axis", "-y");
  const std::map<std::string, Eigen::Vector3f> axes = {
      {"x", Eigen::Vector3f::UnitX()},   {"-x", -Eigen::Vector3f::UnitX()}, {"y", Eigen::Vector3f::UnitY()},
      {"-y", -Eigen::Vector3f::UnitY()}, {"z", Eigen::Vector3f::UnitZ()},   {"-z", -Eigen::Vector3f::UnitZ()}};
  if (axes.count(up_axis))
    estimator_params_.up_prior = axes.at(up_axis);
  else
  {
    up_axis_given_ = false;
    ROS_ERROR("ground_initialization: ~up_axis '%s' is not one of x, -x, y, -y, z, -z; using -y", up_axis.c_str());
  }
  if (mode_ != "auto" && mode_ != "click" && mode_ != "estimate" && mode_ != "tf" && mode_ != "file")
  {
    ROS_ERROR("ground_initialization: ~mode '%s' is not one of auto, click, estimate, tf, file; using auto",
              mode_.c_str());
    mode_ = "auto";
  }
  pub_ = pnh_.advertise<GroundPlaneStamped>("output", 1, true);
}

bool isPrior(const FoundPlane& found)
{
  return found.source.rfind("prior", 0) == 0;
}

// The height: ~sensor_height, else the camera's height over the base frame's floor from tf. The
// plane: tf's when the base frame is linked, else one from ~sensor_height and an explicit ~up_axis.
GroundInitialization::FloorPrior GroundInitialization::floorPrior(const std::string& camera_frame,
                                                                  const ros::Time& stamp)
{
  FloorPrior prior;
  prior.height = static_cast<float>(sensor_height_);
  const bool plane_from_parameters = sensor_height_ >= 0.0 && up_axis_given_;
  std::string error;
  if (!plane_from_parameters && tf_buffer_.canTransform(camera_frame, base_frame_, stamp, ros::Duration(1.0), &error))
  {
    const GroundPlane from_tf =
        groundPlaneFromTransform(tf2::transformToEigen(tf_buffer_.lookupTransform(camera_frame, base_frame_, stamp)));
    const float height = from_tf.sensorHeight();
    if (prior.height < 0.0f)
    {
      prior.height = height;
      ROS_INFO("ground_initialization: sensor height prior from tf (%s -> %s): %.2f m", base_frame_.c_str(),
               camera_frame.c_str(), height);
    }
    prior.plane = FoundPlane{from_tf, camera_frame, "prior from tf (" + base_frame_ + ")"};
  }
  else if (plane_from_parameters)
    prior.plane = FoundPlane{GroundPlane(Eigen::Vector4f(estimator_params_.up_prior.x(), estimator_params_.up_prior.y(),
                                                         estimator_params_.up_prior.z(), prior.height)),
                             camera_frame, "prior from ~sensor_height and ~up_axis"};
  return prior;
}

bool GroundInitialization::estimate(const Cloud& cloud, FoundPlane& found, std::string* no_floor)
{
  no_floor->clear();
  GroundPlaneEstimatorParams params = estimator_params_;
  const FloorPrior prior = floorPrior(cloud.header.frame_id, pcl_conversions::fromPCL(cloud.header.stamp));
  params.height_prior = prior.height;
  // The best level plane whatever its height: the floor when it is in view, else a table top or a seat.
  GroundPlaneEstimatorParams unconstrained = params;
  unconstrained.height_prior = -1.0f;
  GroundPlane seen;
  int seen_inliers = 0;
  const bool saw_plane = GroundPlaneEstimator(unconstrained).estimate(cloud, seen, &seen_inliers);
  GroundPlane plane;
  int inliers = 0;
  const bool found_at_prior =
      params.height_prior < 0.0f ? saw_plane : GroundPlaneEstimator(params).estimate(cloud, plane, &inliers);
  if (params.height_prior < 0.0f)
  {
    plane = seen;
    inliers = seen_inliers;
  }
  // A plane at the prior's height with a small fraction of the support of the best plane in view is
  // a few points that happen to line up (a wall's foot, clutter), not the floor.
  if (found_at_prior && inliers >= min_floor_points_ && inliers >= kMinFloorShareOfBestPlane * seen_inliers)
  {
    ROS_INFO("ground_initialization: floor estimated from %d points, %.2f m below the sensor%s", inliers,
             plane.coefficients[3], params.height_prior >= 0.0f ? " (agrees with the sensor-height prior)" : "");
    found = FoundPlane{plane, cloud.header.frame_id, "estimated"};
    return true;
  }
  std::ostringstream why;
  why.precision(2);
  why << std::fixed << "no floor visible in the cloud from " << cloud.header.frame_id << ": no plane";
  if (params.height_prior >= 0.0f)
    why << " " << params.height_prior << " +- " << params.max_height_error << " m below the sensor";
  why << " with at least " << min_floor_points_ << " points and half the support of the best plane in view";
  if (saw_plane)
    why << "; the largest level plane in view is " << seen.coefficients[3] << " m below the sensor (" << seen_inliers
        << " points: a table or a seat, or a wrong ~sensor_height?), not published";
  if (!prior.plane.source.empty())
    found = prior.plane;
  else
    why << "; no prior plane to fall back on (give ~sensor_height with ~up_axis, or link ~base_frame '" << base_frame_
        << "' to the camera in tf)";
  *no_floor = why.str();
  return !found.source.empty();
}

bool GroundInitialization::initialize()
{
  FoundPlane found;
  if (mode_ == "file" || (mode_ == "auto" && !input_file_.empty()))
  {
    std::string error;
    if (loadGroundPlaneYaml(input_file_, found.plane, &found.frame_id, &error))
      found.source = "file";
    else
      ROS_ERROR("ground_initialization: %s", error.c_str());
  }
  if (found.source.empty() && (mode_ == "tf" || mode_ == "auto"))
  {
    const RosCloudConstPtr cloud = waitForCloud(nh_);
    if (!cloud)
      return false;
    found.frame_id = cloud->header.frame_id;
    const ros::Time stamp = pcl_conversions::fromPCL(cloud->header.stamp);
    std::string error;
    if (tf_buffer_.canTransform(found.frame_id, base_frame_, stamp, ros::Duration(mode_ == "tf" ? 10.0 : 2.0), &error))
    {
      found.plane = groundPlaneFromTransform(
          tf2::transformToEigen(tf_buffer_.lookupTransform(found.frame_id, base_frame_, stamp)));
      found.source = "tf";
    }
    else
      ROS_WARN("ground_initialization: no transform %s -> %s (%s)", base_frame_.c_str(), found.frame_id.c_str(),
               error.c_str());
  }
  if (found.source.empty() && mode_ != "file")
  {
    const RosCloudConstPtr cloud = waitForCloud(nh_);
    if (!cloud)
      return false;
    found.frame_id = cloud->header.frame_id;
    const bool display = std::getenv("DISPLAY") != nullptr;
    if ((mode_ == "click" || mode_ == "auto") && display)
    {
      if (clickPlane(*cloud, found.plane))
        found.source = "clicked";
      else
        ROS_WARN("ground_initialization: clicking cancelled; estimating the plane instead");
    }
    else if (mode_ == "click")
      ROS_WARN("ground_initialization: no display for clicking (DISPLAY unset); estimating the plane instead");
    if (found.source.empty())
    {
      std::string no_floor;
      if (estimate(*cloud, found, &no_floor) && isPrior(found))
        no_floor += "; publishing the " + found.source + " instead";
      if (!no_floor.empty())
        ROS_WARN("ground_initialization: %s", no_floor.c_str());
    }
  }
  if (found.source.empty() || !found.plane.valid())
  {
    ROS_ERROR("ground_initialization: could not obtain a ground plane (mode %s); the detector will keep waiting%s",
              mode_.c_str(), keep_alive_ ? " (trying again; or call ~reestimate)" : "");
    return false;
  }
  accept(found);
  return true;
}

void GroundInitialization::accept(const FoundPlane& found)
{
  ROS_INFO("ground_initialization: ground plane %s in '%s' (%s)", planeText(found.plane).c_str(),
           found.frame_id.c_str(), found.source.c_str());
  {
    std::lock_guard<std::mutex> lock(mutex_);
    current_ = found;
  }
  if (!output_file_.empty())
  {
    std::string error;
    if (!saveGroundPlaneYaml(output_file_, found.plane, found.frame_id, &error))
      ROS_ERROR("ground_initialization: %s", error.c_str());
  }
  publish();
  publishFloorFrame(found);
  checkFixedFrame(found);
}

// The floor frame in the camera's: z the plane's normal towards the camera, the origin the foot of
// the camera on the floor, x the optical axis (z) along the floor (else its y, for a camera looking
// straight down).
Eigen::Isometry3d cameraFromFloor(const GroundPlane& plane)
{
  const Eigen::Vector3d normal = plane.coefficients.head<3>().cast<double>();
  const double norm = normal.norm();
  const double d = plane.coefficients[3] / norm;
  const Eigen::Vector3d up = (d > 0.0 ? 1.0 : -1.0) * normal / norm;
  Eigen::Vector3d forward = Eigen::Vector3d::UnitZ() - up.z() * up;
  if (forward.norm() < 1e-3)
    forward = Eigen::Vector3d::UnitY() - up.y() * up;
  forward.normalize();
  Eigen::Isometry3d camera_from_floor = Eigen::Isometry3d::Identity();
  camera_from_floor.linear().col(0) = forward;
  camera_from_floor.linear().col(1) = up.cross(forward);
  camera_from_floor.linear().col(2) = up;
  camera_from_floor.translation() = -d * normal / norm;
  return camera_from_floor;
}

void GroundInitialization::publishFloorFrame(const FoundPlane& found)
{
  if (!floor_broadcaster_)
    return;
  if (found.frame_id.empty() || found.frame_id == floor_frame_)
  {
    ROS_ERROR("ground_initialization: the plane is in frame '%s', not the camera's: no floor frame '%s' from it",
              found.frame_id.c_str(), floor_frame_.c_str());
    return;
  }
  geometry_msgs::TransformStamped transform = tf2::eigenToTransform(cameraFromFloor(found.plane).inverse());
  transform.header.stamp = ros::Time::now();
  transform.header.frame_id = floor_frame_;
  transform.child_frame_id = found.frame_id;
  floor_broadcaster_->sendTransform(transform);
  ROS_INFO("ground_initialization: static tf %s -> %s: the camera %.2f m above the floor (%s plane)",
           floor_frame_.c_str(), found.frame_id.c_str(), transform.transform.translation.z, found.source.c_str());
}

void GroundInitialization::checkFixedFrame(const FoundPlane& found)
{
  if (fixed_frame_.empty() || fixed_frame_ == floor_frame_)
    return;
  std::string error;
  if (!tf_buffer_.canTransform(fixed_frame_, found.frame_id, ros::Time(0), ros::Duration(2.0), &error))
    return;  // the detector reports a missing transform itself
  const Eigen::Isometry3d fixed_from_floor =
      tf2::transformToEigen(tf_buffer_.lookupTransform(fixed_frame_, found.frame_id, ros::Time(0))) *
      cameraFromFloor(found.plane);
  // The floor frame's z (the floor's normal, up) against the fixed frame's z, and its origin's height.
  const double tilt_deg = std::acos(std::clamp(fixed_from_floor.linear()(2, 2), -1.0, 1.0)) * 180.0 / M_PI;
  const double floor_z = fixed_from_floor.translation().z();
  if (tilt_deg > 10.0 || std::abs(floor_z) > 0.3)
    ROS_ERROR(
        "ground_initialization: the fixed frame '%s' has no floor in it: the floor found in '%s' is %.0f deg "
        "from its z = 0 plane and %.2f m off it, so detections and tracks would not stand on the floor. "
        "For a camera on a tripod use tracking.launch fixed_camera:=true (a floor frame from this plane); on a "
        "robot, fixed_frame must be a frame with z up on the floor (odom, map)",
        fixed_frame_.c_str(), found.frame_id.c_str(), tilt_deg, floor_z);
}

FoundPlane GroundInitialization::currentPlane()
{
  std::lock_guard<std::mutex> lock(mutex_);
  return current_;
}

void GroundInitialization::publish()
{
  const FoundPlane current = currentPlane();
  if (current.source.empty())
    return;
  GroundPlaneStamped msg;
  msg.header.frame_id = current.frame_id;
  for (int i = 0; i < 4; ++i)
    msg.coefficients[i] = current.plane.coefficients[i];
  msg.source = current.source;
  msg.header.stamp = ros::Time::now();
  pub_.publish(msg);
}

bool GroundInitialization::reestimate(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response)
{
  const RosCloudConstPtr cloud = waitForCloud(nh_);
  FoundPlane found;
  const FoundPlane current = currentPlane();
  // An estimated plane is worth more than the prior: a view without floor does not replace it.
  std::string no_floor;
  response.success =
      cloud && estimate(*cloud, found, &no_floor) && (!isPrior(found) || current.source.empty() || isPrior(current));
  if (response.success && isPrior(found))
    no_floor += "; publishing the " + found.source + " instead";
  if (!no_floor.empty())
    ROS_WARN("ground_initialization: %s", no_floor.c_str());
  if (response.success)
  {
    accept(found);
    response.message =
        "new ground plane " + planeText(found.plane) + " in '" + found.frame_id + "' (" + found.source + ")";
  }
  else
    response.message = (no_floor.empty() ? std::string("no cloud") : no_floor) + "; the previous plane stays";
  return true;
}

bool GroundInitialization::republish(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response)
{
  const FoundPlane current = currentPlane();
  response.success = !current.source.empty();
  response.message = response.success ? "re-published " + planeText(current.plane) + " (" + current.source + ")"
                                      : "no ground plane yet";
  if (response.success)
    publish();
  return true;
}

void GroundInitialization::stayUp()
{
  ros::ServiceServer reestimate_service = pnh_.advertiseService("reestimate", &GroundInitialization::reestimate, this);
  ros::ServiceServer republish_service = pnh_.advertiseService("republish", &GroundInitialization::republish, this);
  const double republish_period = ParamReader(pnh_).getDouble("republish_period", 5.0, 0.0, 3600.0);
  ros::WallTimer republish_timer;
  if (republish_period > 0.0)
    republish_timer =
        nh_.createWallTimer(ros::WallDuration(republish_period), [this](const ros::WallTimerEvent&) { publish(); });
  ros::AsyncSpinner spinner(1);  // services and the timer, while this thread retries a missing plane
  spinner.start();
  // Until there is a plane better than the prior (~reestimate may find one meanwhile).
  while (ros::ok() && (currentPlane().source.empty() || isPrior(currentPlane())))
  {
    ros::WallDuration(5.0).sleep();
    if (currentPlane().source.empty())
      initialize();
    else if (isPrior(currentPlane()))
      estimateReplacingPrior();
  }
  ros::waitForShutdown();
}

// With the prior published: the floor estimated from the next cloud replaces it once it is in view.
bool GroundInitialization::estimateReplacingPrior()
{
  const RosCloudConstPtr cloud = waitForCloud(nh_);
  FoundPlane found;
  std::string no_floor;
  const bool estimated = cloud && estimate(*cloud, found, &no_floor) && !isPrior(found);
  if (!no_floor.empty())  // retried every 5 s while the floor stays out of view
    ROS_WARN_THROTTLE(60.0, "ground_initialization: %s; the %s stays (trying again every 5 s)", no_floor.c_str(),
                      currentPlane().source.c_str());
  if (!estimated)
    return false;
  accept(found);
  return true;
}

int GroundInitialization::exitWhenDelivered()
{
  while (ros::ok() && int(pub_.getNumSubscribers()) < wait_for_subscribers_)
  {
    ROS_INFO_THROTTLE(10.0, "ground_initialization: waiting for %d subscriber(s) on %s", wait_for_subscribers_,
                      pub_.getTopic().c_str());
    ros::Duration(0.1).sleep();
  }
  ros::Duration(1.0).sleep();  // let the latched message reach them
  return 0;
}
}  // namespace

int main(int argc, char** argv)
{
  ros::init(argc, argv, "ground_initialization");
  GroundInitialization node{ros::NodeHandle(), ros::NodeHandle("~")};
  const bool found = node.initialize();
  if (node.keepAlive())
  {
    node.stayUp();
    return 0;
  }
  return found ? node.exitWhenDelivered() : 1;
}
