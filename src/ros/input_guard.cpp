#include "rgbd_people_tracking/ros/input_guard.h"

#include "rgbd_people_tracking/ros/parameters.h"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <pcl_conversions/pcl_conversions.h>
#include <sensor_msgs/image_encodings.h>

namespace rgbd_people_tracking
{
CloudLayout cloudLayoutFromMsg(const sensor_msgs::PointCloud2& cloud)
{
  CloudLayout layout;
  layout.width = cloud.width;
  layout.height = cloud.height;
  layout.point_step = cloud.point_step;
  layout.row_step = cloud.row_step;
  layout.is_bigendian = cloud.is_bigendian;
  layout.data_size = cloud.data.size();
  for (const sensor_msgs::PointField& f : cloud.fields)
    layout.fields.push_back(CloudFieldLayout{f.name, f.offset, f.datatype, f.count});
  return layout;
}

ImageLayout imageLayoutFromMsg(const sensor_msgs::Image& image)
{
  ImageLayout layout;
  layout.width = image.width;
  layout.height = image.height;
  layout.step = image.step;
  layout.encoding = image.encoding;
  layout.data_size = image.data.size();
  try
  {
    namespace enc = sensor_msgs::image_encodings;
    const int channels = enc::numChannels(image.encoding), bits = enc::bitDepth(image.encoding);
    if (channels > 0 && channels <= 512 && bits > 0 && bits % 8 == 0)
      layout.bytes_per_pixel = static_cast<uint32_t>(channels * bits / 8);
  }
  catch (const std::runtime_error&)
  {
    layout.bytes_per_pixel = 0;  // unknown encoding
  }
  return layout;
}

CameraInfoLayout cameraInfoLayoutFromMsg(const sensor_msgs::CameraInfo& info)
{
  CameraInfoLayout layout;
  layout.width = info.width;
  layout.height = info.height;
  std::copy(info.K.begin(), info.K.end(), layout.K.begin());
  return layout;
}

std::string senderOf(const ros::M_string& connection_header)
{
  const auto caller = connection_header.find("callerid");
  return caller == connection_header.end() || caller->second.empty() ? "unknown sender" : caller->second;
}

InputGuard::InputGuard(std::string stage, uint64_t max_points, uint64_t max_image_pixels, double input_timeout)
    : stage_(std::move(stage)),
      max_points_(max_points),
      max_image_pixels_(max_image_pixels),
      input_timeout_(input_timeout)
{
}

namespace
{
constexpr double kSilentInputWarningPeriod = 30.0;  // s between two warnings about one silent input

// The published topics of `type` but the stage's own (under `own_namespace`), as a list for a
// message; asks the master without waiting for it (ros::master::getTopics would block this
// stage's timer for as long as the master is down).
std::string publishedTopicsOfType(const std::string& type, const std::string& own_namespace)
{
  XmlRpc::XmlRpcValue request, result, payload;
  request[0] = ros::this_node::getName();
  request[1] = std::string();
  if (!ros::master::execute("getPublishedTopics", request, result, payload, false))
    return "(the master is unreachable)";
  std::string topics;
  for (int i = 0; i < payload.size(); ++i)
    if (std::string(payload[i][1]) == type && std::string(payload[i][0]).rfind(own_namespace + "/", 0) != 0)
      topics += (topics.empty() ? "" : ", ") + std::string(payload[i][0]);
  return topics.empty() ? "none" : topics;
}
}  // namespace

void InputGuard::watch(const std::string& topic, const std::string& type, bool latched)
{
  std::lock_guard<std::mutex> lock(inputs_mutex_);
  WatchedInput& input = inputs_[topic];
  input.type = type;
  input.latched = latched;
  input.last_message = ros::WallTime::now();
}

void InputGuard::received(const std::string& topic)
{
  std::lock_guard<std::mutex> lock(inputs_mutex_);
  const auto input = inputs_.find(topic);
  if (input == inputs_.end())
    return;
  ++input->second.messages;
  input->second.last_message = ros::WallTime::now();
}

std::vector<diagnostic_msgs::DiagnosticStatus> InputGuard::checkInputs()
{
  std::vector<diagnostic_msgs::DiagnosticStatus> statuses;
  const ros::WallTime now = ros::WallTime::now();
  std::lock_guard<std::mutex> lock(inputs_mutex_);
  for (auto& [topic, input] : inputs_)
  {
    diagnostic_msgs::DiagnosticStatus status;
    status.name = "rgbd_people_tracking: " + stage_ + " input " + topic;
    status.hardware_id = topic;  // the stage's own statuses carry its name
    const double silent = (now - input.last_message).toSec();
    const std::string silence = "no data on " + topic + " for " + std::to_string(static_cast<int>(silent)) + " s";
    if (silent <= input_timeout_ || (input.latched && input.messages > 0))
    {
      status.level = diagnostic_msgs::DiagnosticStatus::OK;
      status.message = input.messages > 0 ? "receiving data on " + topic : "waiting for data on " + topic;
    }
    else
    {
      status.level =
          input.messages == 0 ? diagnostic_msgs::DiagnosticStatus::WARN : diagnostic_msgs::DiagnosticStatus::STALE;
      status.message =
          silence + (input.messages == 0 ? "" : " (it had " + std::to_string(input.messages) + " messages)");
      if (input.last_warning.isZero() || (now - input.last_warning).toSec() >= kSilentInputWarningPeriod)
      {
        input.last_warning = now;
        ROS_WARN("%s: %s%s; published topics of type %s: %s", stage_.c_str(), silence.c_str(),
                 input.messages == 0 ? " since it started listening" : ", after it had data", input.type.c_str(),
                 publishedTopicsOfType(input.type, stage_).c_str());
      }
    }
    diagnostic_msgs::KeyValue messages;
    messages.key = "messages";
    messages.value = std::to_string(input.messages);
    status.values.push_back(messages);
    statuses.push_back(status);
  }
  return statuses;
}

bool InputGuard::accept(const sensor_msgs::PointCloud2& cloud, const std::string& topic, const std::string& sender)
{
  return acceptUnless(checkCloudLayout(cloudLayoutFromMsg(cloud), max_points_), topic, sender);
}

bool InputGuard::accept(const sensor_msgs::Image& image, const std::string& topic, const std::string& sender)
{
  return acceptUnless(checkImageLayout(imageLayoutFromMsg(image), max_image_pixels_), topic, sender);
}

bool InputGuard::accept(const sensor_msgs::CameraInfo& info, const std::string& topic, const std::string& sender)
{
  return acceptUnless(checkCameraInfo(cameraInfoLayoutFromMsg(info), max_image_pixels_), topic, sender);
}

bool InputGuard::acceptUnless(const InputCheck& problem, const std::string& topic, const std::string& sender)
{
  if (problem)
    refuse(topic, sender, *problem);
  return !problem;
}

std::shared_ptr<InputGuard> loadInputGuard(const ros::NodeHandle& private_nh)
{
  const ParamReader params(private_nh);
  return std::make_shared<InputGuard>(private_nh.getNamespace(), loadMaxCloudPoints(params), loadMaxImagePixels(params),
                                      loadInputTimeout(params));
}

void InputGuard::refuse(const std::string& topic, const std::string& sender, const InputProblem& problem)
{
  long suppressed = 0;
  if (!log_.refuse(topic, problem.kind, ros::WallTime::now().toSec(), &suppressed))
    return;
  const std::string more = suppressed > 0 ? " (" + std::to_string(suppressed) + " more since the last report)" : "";
  ROS_ERROR("%s: refused a message on %s from %s [%s]: %s%s", stage_.c_str(), topic.c_str(), sender.c_str(),
            problem.kind.c_str(), problem.detail.c_str(), more.c_str());
}

diagnostic_msgs::DiagnosticStatus InputGuard::diagnostics()
{
  diagnostic_msgs::DiagnosticStatus status;
  status.name = "rgbd_people_tracking: input of " + stage_;
  status.hardware_id = stage_;
  const long total = log_.total(), recent = total - total_at_last_status_;
  total_at_last_status_ = total;
  status.level = recent > 0 ? diagnostic_msgs::DiagnosticStatus::WARN : diagnostic_msgs::DiagnosticStatus::OK;
  status.message = recent > 0 ? std::to_string(recent) + " malformed messages refused since the last report"
                              : "no malformed message since the last report";
  for (const auto& [input, count] : log_.refusalsByInput())
  {
    diagnostic_msgs::KeyValue value;
    value.key = "refused on " + input;
    value.value = std::to_string(count);
    status.values.push_back(value);
  }
  return status;
}

void InputGuard::publishDiagnostics(ros::NodeHandle nh)
{
  diagnostics_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
  diagnostics_timer_ = nh.createWallTimer(ros::WallDuration(1.0),
                                          [this](const ros::WallTimerEvent&)
                                          {
                                            diagnostic_msgs::DiagnosticArray array;
                                            array.header.stamp = ros::Time::now();
                                            array.status.push_back(diagnostics());
                                            for (diagnostic_msgs::DiagnosticStatus& input : checkInputs())
                                              array.status.push_back(std::move(input));
                                            diagnostics_pub_.publish(array);
                                          });
}

namespace
{
using CloudEvent = ros::MessageEvent<const Cloud>;

// Called only for serialized messages: roscpp hands a same-process publisher's shared pointer of
// the same type (pcl::PointCloud<PointXYZRGB>) to the callback without deserializing it.
// It refers to the guard without owning it. roscpp's subscription (which holds this helper) can
// outlive the stage: a nodelet unloaded while the manager shuts down keeps its subscription until
// ros::shutdown() clears them all (TopicManager::unsubscribe does nothing once shutdown began). A
// guard owned here would be destroyed then, and its diagnostics timer with it, which removes its
// callbacks from the unloaded nodelet's callback queue, already deleted: the manager died of
// SIGSEGV at shutdown (core dump in the fakenect graph test, 1 run in 6).
class CheckedCloudHelper : public ros::SubscriptionCallbackHelperT<const CloudEvent&>
{
public:
  CheckedCloudHelper(const Callback& callback, const std::shared_ptr<InputGuard>& guard, std::string topic)
      : ros::SubscriptionCallbackHelperT<const CloudEvent&>(callback), guard_(guard), topic_(std::move(topic))
  {
  }

  ros::VoidConstPtr deserialize(const ros::SubscriptionCallbackHelperDeserializeParams& params) override
  {
    const std::shared_ptr<InputGuard> guard = guard_.lock();
    if (!guard)
      return ros::VoidConstPtr();  // the stage is gone: nobody to deliver to
    const std::string sender = params.connection_header ? senderOf(*params.connection_header) : "unknown sender";
    sensor_msgs::PointCloud2 message;
    try
    {
      ros::serialization::IStream stream(params.buffer, params.length);
      ros::serialization::deserialize(stream, message);
    }
    catch (const std::exception& e)
    {
      guard->refuse(topic_, sender, InputProblem{"cloud truncated message", e.what()});
      return ros::VoidConstPtr();
    }
    if (!guard->accept(message, topic_, sender))
      return ros::VoidConstPtr();  // roscpp drops a message whose deserialization gives nothing
    boost::shared_ptr<Cloud> cloud(new Cloud);
    pcl::fromROSMsg(message, *cloud);
    return cloud;
  }

private:
  std::weak_ptr<InputGuard> guard_;
  std::string topic_;
};
}  // namespace

ros::SubscriptionCallbackHelperPtr checkedCloudHelper(const std::function<void(const CloudEvent&)>& callback,
                                                      const std::shared_ptr<InputGuard>& guard,
                                                      const std::string& topic)
{
  return boost::make_shared<CheckedCloudHelper>(callback, guard, topic);
}

ros::Subscriber subscribeCheckedCloud(ros::NodeHandle& nh, const std::string& topic, uint32_t queue_size,
                                      const std::function<void(const CloudEvent&)>& callback,
                                      const std::shared_ptr<InputGuard>& guard)
{
  ros::SubscribeOptions options;
  options.topic = nh.resolveName(topic);
  options.queue_size = queue_size;
  options.md5sum = ros::message_traits::md5sum<Cloud>();
  options.datatype = ros::message_traits::datatype<Cloud>();
  options.helper = checkedCloudHelper(callback, guard, options.topic);
  return nh.subscribe(options);
}
}  // namespace rgbd_people_tracking
