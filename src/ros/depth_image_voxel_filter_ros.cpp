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

InputCheck depthFrameProblem(const sensor_msgs::Image& depth, const sensor_msgs::CameraInfo& info,
                             const sensor_msgs::Image& rgb)
{
  if (depth.encoding != enc::TYPE_16UC1 && depth.encoding != enc::MONO16 && depth.encoding != enc::TYPE_32FC1)
    return InputProblem{"depth encoding",
                        "the depth image's encoding is '" + depth.encoding + "', not 16UC1 (mm) or 32FC1 (m)"};
  if (bool(depth.is_bigendian) != hostIsBigEndian())
    return InputProblem{"depth byte order", std::string("the depth image is ") +
                                                (depth.is_bigendian ? "big" : "little") + "-endian, this host is not"};
  if (info.width != depth.width || info.height != depth.height)
    return InputProblem{"depth camera_info size", "the camera_info is for " + std::to_string(info.width) + "x" +
                                                      std::to_string(info.height) + ", the depth image is " +
                                                      std::to_string(depth.width) + "x" + std::to_string(depth.height)};
  const CameraIntrinsics k = depthIntrinsics(info);
  if (!(std::isfinite(k.fx) && k.fx > 0.0 && std::isfinite(k.fy) && k.fy > 0.0 && std::isfinite(k.cx) &&
        std::isfinite(k.cy)))
    return InputProblem{"depth camera_info P",
                        "the camera_info's P has no finite positive fx, fy (or no finite cx, cy)"};
  if (rgb.encoding != enc::BGR8 && rgb.encoding != enc::RGB8 && rgb.encoding != enc::BGRA8 &&
      rgb.encoding != enc::RGBA8 && rgb.encoding != enc::MONO8)
    return InputProblem{"rgb encoding",
                        "the RGB image's encoding is '" + rgb.encoding + "', not bgr8, rgb8, bgra8, rgba8 or mono8"};
  // The RGB image's size against the depth image's is the core's check (depthImageProblem).
  return std::nullopt;
}

DepthImageVoxelFilterRos::DepthImageVoxelFilterRos(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : nh_(nh), private_nh_(private_nh)
{
  reconfigure_ = std::make_unique<VoxelFilterReconfigure>(private_nh_, filter_, mutex_, "depth_image_voxel_filter");
  guard_ = loadInputGuard(private_nh_);
  guard_->publishDiagnostics(nh_);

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
  watchInput(depth_sub_, "sensor_msgs/Image");
  watchInput(info_sub_, "sensor_msgs/CameraInfo");
  watchInput(rgb_sub_, "sensor_msgs/Image");
  sync_ = std::make_unique<message_filters::Synchronizer<SyncPolicy>>(SyncPolicy(queue_size), depth_sub_, info_sub_,
                                                                      rgb_sub_);
  sync_->registerCallback(&DepthImageVoxelFilterRos::imagesCallback, this);
}

template <typename Message>
void DepthImageVoxelFilterRos::watchInput(message_filters::Subscriber<Message>& subscriber, const std::string& type)
{
  // Each input on its own: the synchronized callback alone could not tell which one is missing.
  const std::string topic = subscriber.getTopic();
  guard_->watch(topic, type);
  subscriber.registerCallback([guard = guard_, topic](const boost::shared_ptr<const Message>&)
                              { guard->received(topic); });
}

void DepthImageVoxelFilterRos::imagesCallback(const ImageEvent& depth_event, const CameraInfoEvent& info_event,
                                              const ImageEvent& rgb_event)
{
  const sensor_msgs::ImageConstPtr& depth = depth_event.getConstMessage();
  const sensor_msgs::CameraInfoConstPtr& info = info_event.getConstMessage();
  const sensor_msgs::ImageConstPtr& rgb = rgb_event.getConstMessage();
  const std::string depth_sender = depth_event.getPublisherName();
  if (!guard_->accept(*depth, depth_sub_.getTopic(), depth_sender) ||
      !guard_->accept(*info, info_sub_.getTopic(), info_event.getPublisherName()) ||
      !guard_->accept(*rgb, rgb_sub_.getTopic(), rgb_event.getPublisherName()))
    return;
  if (const InputCheck problem = depthFrameProblem(*depth, *info, *rgb))
  {
    guard_->refuse(depth_sub_.getTopic(), depth_sender, *problem);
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
    guard_->refuse(rgb_sub_.getTopic(), rgb_event.getPublisherName(),
                   InputProblem{"rgb conversion", std::string("cannot convert the RGB image: ") + e.what()});
    return;
  }
  const CameraIntrinsics intrinsics = depthIntrinsics(*info);
  const std::string mismatch = depthImageProblem(depth_image, intrinsics, bgr->image);
  if (!mismatch.empty())
  {
    guard_->refuse(depth_sub_.getTopic(), depth_sender, InputProblem{"depth and rgb sizes", mismatch});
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
    throttle_.warn("no_depth_in_range", 5.0,
                   "depth_image_voxel_filter: no depth within %.1f to %.1f m in the image "
                   "on %s",
                   filter_.params().min_depth, filter_.params().max_depth, depth_sub_.getTopic().c_str());
  output_pub_.publish(output);
}
}  // namespace rgbd_people_tracking
