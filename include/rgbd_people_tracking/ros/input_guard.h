// ROS side of the input checks (detection/input_validation.h): layouts from the messages, one
// InputGuard per stage instance that logs each refused message (throttled per input and kind,
// naming the topic, the sender and the problem) and publishes the refusal counts on /diagnostics,
// watches each input for silence (a warning naming the topic and the topics of its type that do
// exist; one /diagnostics status per input), and a pcl::PointCloud subscription that checks the
// messages it has to deserialize.
#pragma once

#include <diagnostic_msgs/DiagnosticStatus.h>
#include <functional>
#include <map>
#include <mutex>
#include <memory>
#include <ros/ros.h>
#include <ros/subscription_callback_helper.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <string>
#include <vector>

#include "rgbd_people_tracking/detection/input_validation.h"
#include "rgbd_people_tracking/ros/cloud_types.h"

namespace rgbd_people_tracking
{
CloudLayout cloudLayoutFromMsg(const sensor_msgs::PointCloud2& cloud);
ImageLayout imageLayoutFromMsg(const sensor_msgs::Image& image);
CameraInfoLayout cameraInfoLayoutFromMsg(const sensor_msgs::CameraInfo& info);

// The sender's node name from a connection header ("unknown sender" when there is none).
std::string senderOf(const ros::M_string& connection_header);

constexpr double kDefaultInputTimeout = 3.0;  // s an input may stay silent before it is reported

class InputGuard
{
public:
  // `stage` names this instance in messages and diagnostics (the nodelet's private namespace).
  // Clouds of more than `max_points` points, images and camera_info of more than `max_image_pixels`
  // pixels are refused.
  // An input watched with watch() that stays silent `input_timeout` s is reported.
  explicit InputGuard(std::string stage, uint64_t max_points = kDefaultMaxCloudPoints,
                      uint64_t max_image_pixels = kDefaultMaxImagePixels, double input_timeout = kDefaultInputTimeout);

  uint64_t maxPoints() const { return max_points_; }

  // Checks, and refuses (logs and counts) when the check fails; true when the message is good.
  bool accept(const sensor_msgs::PointCloud2& cloud, const std::string& topic, const std::string& sender);
  bool accept(const sensor_msgs::Image& image, const std::string& topic, const std::string& sender);
  bool accept(const sensor_msgs::CameraInfo& info, const std::string& topic, const std::string& sender);

  void refuse(const std::string& topic, const std::string& sender, const InputProblem& problem);

  // Watches the input `topic` (resolved name) of ROS type `type` (e.g. "sensor_msgs/PointCloud2"):
  // call received(topic) for each message on it. A `latched` input (one message, e.g. the ground
  // plane) is never stale once it had one.
  void watch(const std::string& topic, const std::string& type, bool latched = false);
  void received(const std::string& topic);

  // One status: OK when nothing was refused since the previous call, else WARN; refusals per input.
  diagnostic_msgs::DiagnosticStatus diagnostics();

  // One status per watched input: OK while data arrives, WARN "no data on TOPIC for N s" when
  // none ever came, STALE when it had data and stopped. Logs (throttled) each input silent for
  // longer than the timeout, with the topics of its type that exist. Call about once a second.
  std::vector<diagnostic_msgs::DiagnosticStatus> checkInputs();

  // Publishes diagnostics() on /diagnostics once a second (stages without diagnostics of their own).
  void publishDiagnostics(ros::NodeHandle nh);

private:
  bool acceptUnless(const InputCheck& problem, const std::string& topic, const std::string& sender);

  struct WatchedInput
  {
    std::string type;
    bool latched = false;
    long messages = 0;
    ros::WallTime last_message;  // or the start of the watch while there was none
    ros::WallTime last_warning;
  };

  std::string stage_;
  uint64_t max_points_, max_image_pixels_;
  double input_timeout_;
  std::mutex inputs_mutex_;
  std::map<std::string, WatchedInput> inputs_;
  RefusalLog log_;
  long total_at_last_status_ = 0;
  ros::Publisher diagnostics_pub_;
  ros::WallTimer diagnostics_timer_;
};

// An InputGuard named after the private namespace, with ~max_points, ~max_image_pixels and ~input_timeout.
std::shared_ptr<InputGuard> loadInputGuard(const ros::NodeHandle& private_nh);

// The subscription's deserializer: checks with `guard` while it exists (it does not own it: the
// subscription may outlive the stage at shutdown), gives nothing for a refused message or once the
// guard is gone.
ros::SubscriptionCallbackHelperPtr checkedCloudHelper(
    const std::function<void(const ros::MessageEvent<const Cloud>&)>& callback,
    const std::shared_ptr<InputGuard>& guard, const std::string& topic);

// Subscribes `topic` as pcl::PointCloud: messages from a nodelet in the same manager arrive as the
// publisher's shared pointer (no serialization, nothing to check), serialized ones are read as a
// sensor_msgs/PointCloud2, checked by `guard` and only then converted (pcl_ros's own deserializer
// reads them unchecked).
ros::Subscriber subscribeCheckedCloud(ros::NodeHandle& nh, const std::string& topic, uint32_t queue_size,
                                      const std::function<void(const ros::MessageEvent<const Cloud>&)>& callback,
                                      const std::shared_ptr<InputGuard>& guard);
}  // namespace rgbd_people_tracking
