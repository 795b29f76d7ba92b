// ground_initialization: finds the floor for one sensor, publishes it latched on
// ~output (e.g. /camera/ground_initialization/output), optionally saves it, then exits.
//
// ~mode: auto (default: file if ~input_file, else tf if the base frame is linked to the camera,
//        else click when a display is available, else estimate), click, estimate, tf, file.
// ~input_file / ~output_file: yaml `ground_plane: [a, b, c, d]`; the output is written atomically.
// ~sensor_height: prior for estimate (m, < 0 unknown). ~up_axis: the sensor's up direction in its
//        optical frame for estimate: -y (default, landscape), x or -x (portrait), ...
// ~base_frame: for tf (default base_link).
// ~keep_alive: stay up so detectors started later still get the latched plane (default false:
//        exit once ~wait_for_subscribers subscribers have connected).
#include <opencv2/highgui.hpp>
#include <opencv2/imgproc.hpp>
#include <pcl_conversions/pcl_conversions.h>
#include <pcl_ros/point_cloud.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <cstdlib>
#include <map>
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
      [&](const ros::MessageEvent<const sensor_msgs::PointCloud2>& event) {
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
}  // namespace

int main(int argc, char** argv)
{
  ros::init(argc, argv, "ground_initialization");
  ros::NodeHandle nh, pnh("~");
  const ParamReader params(pnh);
  std::string mode = params.getString("mode", "auto");
  const std::string input_file = params.getString("input_file", "");
  const std::string output_file = params.getString("output_file", "");
  const std::string base_frame = params.getString("base_frame", "base_link");
  const bool keep_alive = params.getBool("keep_alive", false);
  const int wait_for_subscribers = params.getInt("wait_for_subscribers", 1, 0, 1000);
  GroundPlaneEstimatorParams estimator_params;
  estimator_params.height_prior = params.getDouble("sensor_height", -1.0, -1.0, 20.0);
  estimator_params.max_tilt_deg = params.getDouble("max_tilt_deg", estimator_params.max_tilt_deg, 1.0, 89.0);
  const std::string up_axis = params.getString("up_axis", "-y");
  const std::map<std::string, Eigen::Vector3f> axes = { { "x", Eigen::Vector3f::UnitX() },  { "-x", -Eigen::Vector3f::UnitX() },
                                                        { "y", Eigen::Vector3f::UnitY() },  { "-y", -Eigen::Vector3f::UnitY() },
                                                        { "z", Eigen::Vector3f::UnitZ() },  { "-z", -Eigen::Vector3f::UnitZ() } };
  if (axes.count(up_axis))
    estimator_params.up_prior = axes.at(up_axis);
  else
    ROS_ERROR("ground_initialization: ~up_axis '%s' is not one of x, -x, y, -y, z, -z; using -y", up_axis.c_str());

  if (mode != "auto" && mode != "click" && mode != "estimate" && mode != "tf" && mode != "file")
  {
    ROS_ERROR("ground_initialization: ~mode '%s' is not one of auto, click, estimate, tf, file; using auto",
              mode.c_str());
    mode = "auto";
  }
  tf2_ros::Buffer tf_buffer;
  tf2_ros::TransformListener tf_listener(tf_buffer);

  GroundPlane plane;
  std::string frame_id, source;
  if (mode == "file" || (mode == "auto" && !input_file.empty()))
  {
    std::string error;
    if (loadGroundPlaneYaml(input_file, plane, &frame_id, &error))
      source = "file";
    else
      ROS_ERROR("ground_initialization: %s", error.c_str());
  }
  if (source.empty() && (mode == "tf" || mode == "auto"))
  {
    const RosCloudConstPtr cloud = waitForCloud(nh);
    if (!cloud)
      return 0;
    frame_id = cloud->header.frame_id;
    const ros::Time stamp = pcl_conversions::fromPCL(cloud->header.stamp);
    std::string error;
    if (tf_buffer.canTransform(frame_id, base_frame, stamp, ros::Duration(mode == "tf" ? 10.0 : 2.0), &error))
    {
      plane = groundPlaneFromTransform(tf2::transformToEigen(tf_buffer.lookupTransform(frame_id, base_frame, stamp)));
      source = "tf";
    }
    else
      ROS_WARN("ground_initialization: no transform %s -> %s (%s)", base_frame.c_str(), frame_id.c_str(),
               error.c_str());
  }
  if (source.empty() && mode != "file")
  {
    const RosCloudConstPtr cloud = waitForCloud(nh);
    if (!cloud)
      return 0;
    frame_id = cloud->header.frame_id;
    const bool display = std::getenv("DISPLAY") != nullptr;
    if ((mode == "click" || mode == "auto") && display)
    {
      if (clickPlane(*cloud, plane))
        source = "clicked";
      else
        ROS_WARN("ground_initialization: clicking cancelled; estimating the plane instead");
    }
    else if (mode == "click")
      ROS_WARN("ground_initialization: no display for clicking (DISPLAY unset); estimating the plane instead");
    if (source.empty())
    {
      GroundPlaneEstimator estimator(estimator_params);
      int inliers = 0;
      if (estimator.estimate(*cloud, plane, &inliers))
      {
        source = "estimated";
        ROS_INFO("ground_initialization: floor estimated from %d points", inliers);
      }
    }
  }
  if (source.empty() || !plane.valid())
  {
    ROS_ERROR("ground_initialization: could not obtain a ground plane (mode %s); the detector will keep waiting",
              mode.c_str());
    return 1;
  }
  ROS_INFO("ground_initialization: ground plane [%.5f %.5f %.5f %.5f] in '%s' (%s)", plane.coefficients[0],
           plane.coefficients[1], plane.coefficients[2], plane.coefficients[3], frame_id.c_str(), source.c_str());
  if (!output_file.empty())
  {
    std::string error;
    if (!saveGroundPlaneYaml(output_file, plane, frame_id, &error))
      ROS_ERROR("ground_initialization: %s", error.c_str());
  }

  ros::Publisher pub = pnh.advertise<GroundPlaneStamped>("output", 1, true);
  GroundPlaneStamped msg;
  msg.header.frame_id = frame_id;
  msg.header.stamp = ros::Time::now();
  for (int i = 0; i < 4; ++i)
    msg.coefficients[i] = plane.coefficients[i];
  msg.source = source;
  pub.publish(msg);

  if (keep_alive)
  {
    ros::spin();
    return 0;
  }
  while (ros::ok() && int(pub.getNumSubscribers()) < wait_for_subscribers)
  {
    ROS_INFO_THROTTLE(10.0, "ground_initialization: waiting for %d subscriber(s) on %s", wait_for_subscribers,
                      pub.getTopic().c_str());
    ros::Duration(0.1).sleep();
  }
  ros::Duration(1.0).sleep();  // let the latched message reach them
  return 0;
}
