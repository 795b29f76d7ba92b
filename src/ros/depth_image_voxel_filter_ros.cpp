#include "rgbd_people_tracking/ros/depth_image_voxel_filter_ros.h"

#include <cmath>
#include <cv_bridge/cv_bridge.h>
#include <pcl_conversions/pcl_conversions.h>
#include <sensor_msgs/image_encodings.h>

#include "rgbd_people_tracking/ros/cloud_types.h"

namespace rgbd_people_tracking
{
namespace
{
namespace enc = sensor_msgs::image_encodings;

bool littleEndianHost()
{
  const std::uint16_t one = 1;
  return *reinterpret_cast<const unsigned char*>(&one) == 1;
}

std::string imageLayoutProblem(const sensor_msgs::Image& image, const char* what)
{
  const std::size_t bytes_per_pixel = std::size_t(enc::bitDepth(image.encoding) / 8) * enc::numChannels(image.encoding);
  const std::string size = std::to_string(image.width) + "x" + std::to_string(image.height);
  if (image.width == 0 || image.height == 0) return std::string("the ") + what + " image is empty (" + size + ")";
  if (image.step < std::size_t(image.width) * bytes_per_pixel)
    return std::string("the ") + what + " image's step " + std::to_string(image.step) + " is less than width " +
           std::to_string(image.width) + " x " + std::to_string(bytes_per_pixel) + " bytes";
  if (image.data.size() < std::size_t(image.step) * image.height)
    return std::string("the ") + what + " image has " + std::to_string(image.data.size()) + " bytes of data, " + size +
           " at step " + std::to_string(image.step) + " needs " + std::to_string(std::size_t(image.step) * image.height);
  if (bytes_per_pixel > 1 && enc::bitDepth(image.encoding) > 8 && bool(image.is_bigendian) == littleEndianHost())
    return std::string("the ") + what + " image is " + (image.is_bigendian ? "big" : "little") +
           "-endian, this host is not";
  return std::string();
}

// depth_image_proc's camera model: the projection matrix P (K when P is unset).
CameraIntrinsics depthIntrinsics(const sensor_msgs::CameraInfo& info)
{
  const bool has_p = info.P[0] != 0.0;
  CameraIntrinsics k;
  k.fx = has_p ? info.P[0] : info.K[0];
  k.cx = has_p ? info.P[2] : info.K[2];
  k.fy = has_p ? info.P[5] : info.K[4];
  k.cy = has_p ? info.P[6] : info.K[5];
  k.width = int(info.width);
  k.height = int(info.height);
  return k;
}
}  // namespace

std::string depthImagesProblem(const sensor_msgs::Image& depth, const sensor_msgs::CameraInfo& info,
                               const sensor_msgs::Image& rgb)
{
  if (depth.encoding != enc::TYPE_16UC1 && depth.encoding != enc::MONO16 && depth.encoding != enc::TYPE_32FC1)
    return "the depth image's encoding is '" + depth.encoding + "', not 16UC1 (mm) or 32FC1 (m)";
  std::string problem = imageLayoutProblem(depth, "depth");
  if (!problem.empty()) return problem;
  const CameraIntrinsics k = depthIntrinsics(info);
  if (!(std::isfinite(k.fx) && k.fx > 0.0 && std::isfinite(k.fy) && k.fy > 0.0 && std::isfinite(k.cx) &&
        std::isfinite(k.cy)))
    return "the camera_info has no finite positive fx, fy (or no finite cx, cy)";
  if (info.width != depth.width || info.height != depth.height)
    return "the camera_info is for " + std::to_string(info.width) + "x" + std::to_string(info.height) +
           ", the depth image is " + std::to_string(depth.width) + "x" + std::to_string(depth.height);
  if (rgb.encoding != enc::BGR8 && rgb.encoding != enc::RGB8 && rgb.encoding != enc::BGRA8 && rgb.encoding != enc::RGBA8 &&
      rgb.encoding != enc::MONO8)
    return "the RGB image's encoding is '" + rgb.encoding + "', not bgr8, rgb8, bgra8, rgba8 or mono8";
  problem = imageLayoutProblem(rgb, "RGB");
  if (!problem.empty()) return problem;
  // The RGB image's size against the depth image's is the core's check (depthImageProblem).
  return std::string();
}

DepthImageVoxelFilterRos::DepthImageVoxelFilterRos(ros::NodeHandle nh, ros::NodeHandle private_nh)
  : nh_(nh), private_nh_(private_nh)
{
  reconfigure_ = std::make_unique<VoxelFilterReconfigure>(private_nh_, filter_, mutex_, "depth_image_voxel_filter");

  int queue_size = 5;
  private_nh_.param("queue_size", queue_size, queue_size);
  if (queue_size < 1)
  {
    ROS_ERROR("depth_image_voxel_filter: ~queue_size must be at least 1, got %d; using 5", queue_size);
    queue_size = 5;
  }
  output_pub_ = private_nh_.advertise<Cloud>("output", 1);
  depth_sub_.subscribe(nh_, "depth_registered/image_raw", 2);
  info_sub_.subscribe(nh_, "depth_registered/camera_info", 2);
  rgb_sub_.subscribe(nh_, "rgb/image_color", 2);
  sync_ = std::make_unique<message_filters::Synchronizer<SyncPolicy>>(SyncPolicy(queue_size), depth_sub_, info_sub_,
                                                                       rgb_sub_);
  sync_->registerCallback(boost::bind(&DepthImageVoxelFilterRos::imagesCallback, this, boost::placeholders::_1,
                                      boost::placeholders::_2, boost::placeholders::_3));
}

void DepthImageVoxelFilterRos::reportBadFrame(const std::string& problem)
{
  // Throttled per problem: the same one every 5 s at most, a different one at once.
  const ros::WallTime now = ros::WallTime::now();
  if (problem == last_problem_ && (now - last_problem_time_).toSec() < 5.0) return;
  last_problem_ = problem;
  last_problem_time_ = now;
  ROS_ERROR("depth_image_voxel_filter: %s; ignoring the frame", problem.c_str());
}

void DepthImageVoxelFilterRos::imagesCallback(const sensor_msgs::ImageConstPtr& depth,
                                              const sensor_msgs::CameraInfoConstPtr& info,
                                              const sensor_msgs::ImageConstPtr& rgb)
{
  const std::string problem = depthImagesProblem(*depth, *info, *rgb);
  if (!problem.empty())
  {
    reportBadFrame(problem + " (" + depth_sub_.getTopic() + ", " + info_sub_.getTopic() + ", " + rgb_sub_.getTopic() +
                   ")");
    return;
  }
  // The depth buffer is read in place; the RGB image too when it is bgr8 (converted otherwise).
  const int type = depth->encoding == enc::TYPE_32FC1 ? CV_32FC1 : CV_16UC1;
  const cv::Mat depth_image(int(depth->height), int(depth->width), type, const_cast<std::uint8_t*>(depth->data.data()),
                            depth->step);
  cv_bridge::CvImageConstPtr bgr;
  try
  {
    bgr = cv_bridge::toCvShare(rgb, enc::BGR8);
  }
  catch (const cv_bridge::Exception& e)
  {
    reportBadFrame("cannot convert the RGB image on " + rgb_sub_.getTopic() + ": " + e.what());
    return;
  }
  const CameraIntrinsics intrinsics = depthIntrinsics(*info);
  const std::string mismatch = depthImageProblem(depth_image, intrinsics, bgr->image);
  if (!mismatch.empty())
  {
    reportBadFrame(mismatch + " (" + depth_sub_.getTopic() + ", " + rgb_sub_.getTopic() + ")");
    return;
  }
  RosCloudPtr output(new Cloud);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    filter_.filterDepthImage(depth_image, intrinsics, bgr->image, *output);
  }
  output->header = pcl_conversions::toPCL(depth->header);
  ROS_DEBUG_NAMED("zero_copy", "depth_image_voxel_filter: publish cloud %p stamp %lu",
                  static_cast<const void*>(output.get()), static_cast<unsigned long>(output->header.stamp));
  if (output->empty())
    ROS_WARN_THROTTLE(5.0, "depth_image_voxel_filter: no depth within %.1f to %.1f m in the image on %s",
                      filter_.params().min_depth, filter_.params().max_depth, depth_sub_.getTopic().c_str());
  output_pub_.publish(output);
}
}  // namespace rgbd_people_tracking
