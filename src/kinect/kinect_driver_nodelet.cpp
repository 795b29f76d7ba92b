// rgbd_people_tracking/kinect_driver: a Kinect v1 through libfreenect (KinectDevice), published on
// the topics the detection module reads, in the nodelet's namespace (the camera's):
//   rgb/image_color (rgb8), rgb/camera_info, depth_registered/image_raw (16UC1 mm),
//   depth_registered/camera_info; all in ~frame_id (default camera_rgb_optical_frame), stamped
//   with the ROS time a frame arrives. Loaded into the detection module's manager, the images reach
//   the voxel filter as shared pointers (no copy, no serialisation).
// Without a Kinect (or when it is unplugged) it logs why, throttled, and tries again every
// ~retry_period s; a Kinect that is open but sends nothing for ~stall_timeout s is reopened.
// Parameters: ~device_index (0), ~frame_id, ~fx ~fy ~cx ~cy (the RGB camera's intrinsics; the
// Kinect v1's 525, 525, 319.5, 239.5), ~disparity_baseline ~disparity_focal ~disparity_offset
// (KinectDepth's model for libraries without registered depth, e.g. fakenect), ~retry_period (2 s),
// ~stall_timeout (3 s).
#include <atomic>
#include <memory>
#include <thread>

#include <boost/make_shared.hpp>

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/image_encodings.h>

#include "rgbd_people_tracking/kinect/kinect_device.h"
#include "rgbd_people_tracking/ros/param_reader.h"

namespace rgbd_people_tracking
{
class KinectDriverNodelet : public nodelet::Nodelet
{
public:
  ~KinectDriverNodelet() override
  {
    running_ = false;
    if (worker_.joinable())
      worker_.join();
  }

private:
  void onInit() override
  {
    ros::NodeHandle& nh = getNodeHandle();
    const ParamReader params(getPrivateNodeHandle());
    KinectDeviceOptions options;
    options.index = params.getInt("device_index", 0, 0, 64);
    options.disparity.baseline = params.getDouble("disparity_baseline", options.disparity.baseline, 0.01, 1.0);
    options.disparity.focal = params.getDouble("disparity_focal", options.disparity.focal, 100.0, 5000.0);
    options.disparity.offset = params.getDouble("disparity_offset", options.disparity.offset, 100.0, 2047.0);
    frame_id_ = params.getString("frame_id", "camera_rgb_optical_frame");
    retry_period_ = params.getDouble("retry_period", 2.0, 0.1, 60.0);
    stall_timeout_ = params.getDouble("stall_timeout", 3.0, 0.5, 60.0);
    info_ = cameraInfo(params.getDouble("fx", 525.0, 1.0, 1e4), params.getDouble("fy", 525.0, 1.0, 1e4),
                       params.getDouble("cx", 319.5, 0.0, KinectDevice::kWidth),
                       params.getDouble("cy", 239.5, 0.0, KinectDevice::kHeight));

    rgb_pub_ = nh.advertise<sensor_msgs::Image>("rgb/image_color", 2);
    rgb_info_pub_ = nh.advertise<sensor_msgs::CameraInfo>("rgb/camera_info", 2);
    depth_pub_ = nh.advertise<sensor_msgs::Image>("depth_registered/image_raw", 2);
    depth_info_pub_ = nh.advertise<sensor_msgs::CameraInfo>("depth_registered/camera_info", 2);
    device_ = std::make_unique<KinectDevice>(
        options, [this](const std::uint16_t* mm, std::uint32_t) { publishDepth(mm); },
        [this](const std::uint8_t* rgb, std::uint32_t) { publishRgb(rgb); });
    device_index_ = options.index;
    worker_ = std::thread(&KinectDriverNodelet::run, this);
  }

  sensor_msgs::CameraInfo cameraInfo(double fx, double fy, double cx, double cy) const
  {
    sensor_msgs::CameraInfo info;
    info.header.frame_id = frame_id_;
    info.width = KinectDevice::kWidth;
    info.height = KinectDevice::kHeight;
    info.distortion_model = "plumb_bob";
    info.D.assign(5, 0.0);
    info.K = {fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0};
    info.R = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
    info.P = {fx, 0.0, cx, 0.0, 0.0, fy, cy, 0.0, 0.0, 0.0, 1.0, 0.0};
    return info;
  }

  // The device thread: open, stream, and on any failure say why and try again.
  void run()
  {
    while (running_ && ros::ok())
    {
      if (!device_->isOpen())
      {
        const std::string why = device_->open();
        if (!why.empty())
        {
          NODELET_ERROR_THROTTLE(10.0, "kinect_driver: %s; trying again every %.1f s", why.c_str(), retry_period_);
          pause(retry_period_);
          continue;
        }
        NODELET_INFO("kinect_driver: streaming Kinect #%d into %s: %s", device_index_,
                     getNodeHandle().getNamespace().c_str(),
                     device_->registeredDepth() ? "depth registered to RGB by libfreenect"
                                                : "11-bit disparity converted to mm (no registered mode in "
                                                  "this libfreenect, e.g. fakenect): depth in the IR camera's pixels");
        last_frame_ = ros::WallTime::now();
      }
      std::string why = device_->processEvents(100);
      if (why.empty() && (ros::WallTime::now() - last_frame_).toSec() > stall_timeout_)
        why = "no frame for " + std::to_string(stall_timeout_) + " s";
      if (!why.empty())
      {
        NODELET_ERROR_THROTTLE(10.0, "kinect_driver: Kinect #%d: %s; reopening it every %.1f s", device_index_,
                               why.c_str(), retry_period_);
        device_->close();
        pause(retry_period_);
      }
    }
    device_->close();
  }

  void pause(double seconds)
  {
    const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(seconds);
    while (running_ && ros::ok() && ros::WallTime::now() < until)
      ros::WallDuration(0.05).sleep();
  }

  sensor_msgs::ImagePtr image(const std::string& encoding, int bytes_per_pixel, const void* data)
  {
    auto message = boost::make_shared<sensor_msgs::Image>();
    message->header.stamp = ros::Time::now();
    message->header.frame_id = frame_id_;
    message->width = KinectDevice::kWidth;
    message->height = KinectDevice::kHeight;
    message->encoding = encoding;
    message->is_bigendian = false;  // libfreenect's values are in host order, little-endian on PCs
    message->step = KinectDevice::kWidth * bytes_per_pixel;
    const auto* bytes = static_cast<const std::uint8_t*>(data);
    message->data.assign(bytes, bytes + message->step * message->height);
    last_frame_ = ros::WallTime::now();
    return message;
  }

  void publish(const ros::Publisher& image_pub, const ros::Publisher& info_pub, const sensor_msgs::ImagePtr& message)
  {
    auto info = boost::make_shared<sensor_msgs::CameraInfo>(info_);
    info->header = message->header;
    info_pub.publish(info);
    image_pub.publish(message);
  }

  void publishDepth(const std::uint16_t* millimetres)
  {
    publish(depth_pub_, depth_info_pub_, image(sensor_msgs::image_encodings::TYPE_16UC1, 2, millimetres));
  }

  void publishRgb(const std::uint8_t* rgb)
  {
    publish(rgb_pub_, rgb_info_pub_, image(sensor_msgs::image_encodings::RGB8, 3, rgb));
  }

  std::unique_ptr<KinectDevice> device_;
  int device_index_ = 0;
  std::string frame_id_;
  double retry_period_ = 2.0, stall_timeout_ = 3.0;
  sensor_msgs::CameraInfo info_;
  ros::Publisher rgb_pub_, rgb_info_pub_, depth_pub_, depth_info_pub_;
  ros::WallTime last_frame_;  // set and read on the device thread only
  std::atomic<bool> running_{true};
  std::thread worker_;
};
}  // namespace rgbd_people_tracking

PLUGINLIB_EXPORT_CLASS(rgbd_people_tracking::KinectDriverNodelet, nodelet::Nodelet)
