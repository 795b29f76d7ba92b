#include "rgbd_people_tracking/ros/people_detector_ros.h"

#include <cmath>
#include <pcl_conversions/pcl_conversions.h>
#include <pcl_ros/point_cloud.h>
#include <tf2_eigen/tf2_eigen.h>

#include "rgbd_people_tracking/DetectionArray.h"
#include "rgbd_people_tracking/ros/message_conversions.h"
#include "rgbd_people_tracking/ros/parameters.h"

namespace rgbd_people_tracking
{
PeopleDetectorRos::PeopleDetectorRos(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : nh_(nh), private_nh_(private_nh), tf_listener_(tf_buffer_)
{
  const ParamReader params(private_nh_);
  params_ = loadPeopleDetectorNodeParams(params, VoxelFilterParams().voxel_size);
  params_.voxel_size = initialVoxelSize();
  private_nh_.setParam("voxel_size_in_use", params_.voxel_size);
  fixed_frame_ = params_.fixed_frame;
  base_frame_ = params_.base_frame;
  ground_source_ = params_.ground_source;
  max_image_delay_ = params_.max_image_delay;
  ground_guard_ = params_;
  input_guard_ = loadInputGuard(private_nh_);

  try
  {
    detector_ = std::make_unique<PeopleDetector>(params_);
    detector_ready_ = true;
  }
  catch (const std::exception& e)
  {
    detector_error_ = e.what();
    ROS_ERROR("people_detector: cannot load the classifier: %s. The detector stays idle until this is fixed.",
              e.what());
  }

  if (ground_source_ == "parameter")
  {
    const std::vector<double>& c = params_.ground_plane;
    GroundPlane plane(Eigen::Vector4f(c.size() == 4 ? c[0] : 0, c.size() == 4 ? c[1] : 0, c.size() == 4 ? c[2] : 0,
                                      c.size() == 4 ? c[3] : 0));
    if (c.size() != 4)
      ROS_ERROR("people_detector: ground_source is 'parameter' but ~ground_plane [a, b, c, d] is missing or invalid");
    else if (acceptGround(plane, "", private_nh_.resolveName("ground_plane"), "the parameter server"))
      ground_ = plane;
  }

  reconfigure_ = std::make_unique<ReconfigureForwarder<PeopleDetectorConfig, PeopleDetectorNodeParams>>(
      private_nh_, peopleDetectorParamTable(), params_,
      [this](const PeopleDetectorNodeParams& requested, const PeopleDetectorNodeParams& previous)
      { return reconfigure(requested, previous); },
      "people_detector");
  voxel_filter_sub_ =
      nh_.subscribe(params_.voxel_filter + "/parameter_updates", 1, &PeopleDetectorRos::voxelFilterCallback, this);

  assembler_.emplace(max_image_delay_);
  // Relative names (launch/detection_module.launch remaps `detections` to /detector/output).
  detections_pub_ = nh_.advertise<DetectionArray>("detections", 5);
  input_guard_->publishDiagnostics(nh_);
  image_sub_ = nh_.subscribe("rgb/image_color", 5, &PeopleDetectorRos::imageCallback, this);
  info_sub_ = nh_.subscribe("rgb/camera_info", 1, &PeopleDetectorRos::cameraInfoCallback, this);
  input_guard_->watch(image_sub_.getTopic(), "sensor_msgs/Image");
  input_guard_->watch(info_sub_.getTopic(), "sensor_msgs/CameraInfo");
  if (ground_source_ == "topic")
  {
    ground_sub_ = nh_.subscribe("ground_initialization/output", 1, &PeopleDetectorRos::groundCallback, this);
    input_guard_->watch(ground_sub_.getTopic(), "rgbd_people_tracking/GroundPlaneStamped", true);
  }

  tf_filter_ = std::make_unique<tf2_ros::MessageFilter<Cloud>>(tf_buffer_, fixed_frame_, 5, nh_);
  tf_filter_->registerCallback(boost::bind(&PeopleDetectorRos::cloudCallback, this, boost::placeholders::_1));
  tf_filter_->registerFailureCallback(
      [this](const RosCloudConstPtr& cloud, tf2_ros::filter_failure_reasons::FilterFailureReason)
      {
        throttle_.warn("no_transform", 5.0,
                       "people_detector: no transform from '%s' to the fixed frame '%s' at the "
                       "cloud's stamp %.3f; dropping the cloud",
                       cloud->header.frame_id.c_str(), fixed_frame_.c_str(),
                       pcl_conversions::fromPCL(cloud->header.stamp).toSec());
      });
  const std::string cloud_topic = nh_.resolveName("voxel_grid/output");
  input_guard_->watch(cloud_topic, "sensor_msgs/PointCloud2");
  cloud_sub_ = subscribeCheckedCloud(
      nh_, cloud_topic, 2,
      [this, cloud_topic](const ros::MessageEvent<const Cloud>& event)
      {
        input_guard_->received(cloud_topic);
        tf_filter_->add(event);
      },
      input_guard_);
}

PeopleDetectorNodeParams PeopleDetectorRos::reconfigure(const PeopleDetectorNodeParams& requested,
                                                        const PeopleDetectorNodeParams& previous)
{
  const std::string problem = peopleDetectorProblem(requested);
  if (!problem.empty())
  {
    ROS_ERROR("people_detector: %s; keeping the previous values", problem.c_str());
    return previous;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  const float voxel_size = params_.voxel_size;  // follows the voxel filter, not this server
  params_ = requested;
  params_.voxel_size = voxel_size;
  if (detector_ready_)
    detector_->setParams(params_);
  return params_;
}

float PeopleDetectorRos::initialVoxelSize() const
{
  // Before the voxel filter's server has published its config: what its parameters say.
  const std::string filter = nh_.resolveName(params_.voxel_filter);
  double size = 0.0;
  if (!nh_.getParam(params_.voxel_filter + "/voxel_size", size) &&
      !nh_.getParam(params_.voxel_filter + "/leaf_size", size))
  {
    ROS_INFO(
        "people_detector: %s has no voxel_size (nor leaf_size) parameter yet; starting with %.3f m until its "
        "dynamic_reconfigure server tells",
        filter.c_str(), params_.voxel_size);
    return params_.voxel_size;
  }
  if (!(size > 0.0) || !std::isfinite(size))
  {
    ROS_ERROR("people_detector: %s/voxel_size = %g is not a positive size; using %.3f m", filter.c_str(), size,
              params_.voxel_size);
    return params_.voxel_size;
  }
  return static_cast<float>(size);
}

void PeopleDetectorRos::voxelFilterCallback(const dynamic_reconfigure::Config& config)
{
  double size = 0.0;
  bool found = false;
  for (const auto& value : config.doubles)
    if (value.name == "voxel_size" || value.name == "leaf_size")
    {
      size = value.value;
      found = true;
    }
  if (!found)
    return;
  if (!(size > 0.0) || !std::isfinite(size))
  {
    throttle_.error("voxel_size", 5.0,
                    "people_detector: the voxel filter %s reports a voxel size of %g; keeping "
                    "%.3f m",
                    voxel_filter_sub_.getTopic().c_str(), size, params_.voxel_size);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (static_cast<float>(size) == params_.voxel_size)
      return;
    params_.voxel_size = static_cast<float>(size);
    if (detector_ready_)
      detector_->setParams(params_);
  }
  ROS_INFO("people_detector: voxel size %.3f m, following %s", size, voxel_filter_sub_.getTopic().c_str());
  private_nh_.setParam("voxel_size_in_use", size);
}

void PeopleDetectorRos::imageCallback(const ros::MessageEvent<const sensor_msgs::Image>& event)
{
  const sensor_msgs::ImageConstPtr& image = event.getConstMessage();
  input_guard_->received(image_sub_.getTopic());
  if (!input_guard_->accept(*image, image_sub_.getTopic(), event.getPublisherName()))
    return;
  std::vector<AssembledFrame> ready;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ready = assembler_->addImage(image);
  }
  processFrames(ready);
}

void PeopleDetectorRos::cameraInfoCallback(const ros::MessageEvent<const sensor_msgs::CameraInfo>& event)
{
  input_guard_->received(info_sub_.getTopic());
  if (!input_guard_->accept(*event.getConstMessage(), info_sub_.getTopic(), event.getPublisherName()))
    return;
  std::vector<AssembledFrame> ready;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ready = assembler_->setCameraInfo(event.getConstMessage());
  }
  processFrames(ready);
}

bool PeopleDetectorRos::acceptGround(const GroundPlane& plane, const std::string& plane_frame, const std::string& input,
                                     const std::string& sender)
{
  InputCheck problem =
      checkGroundPlane(plane.coefficients, ground_guard_.min_sensor_height, ground_guard_.max_sensor_height);
  if (!problem && ground_source_ != "tf" && !plane_frame.empty() &&
      tf_buffer_.canTransform(plane_frame, base_frame_, ros::Time(0)))
  {
    try
    {
      const GroundPlane tf_floor = groundPlaneFromTransform(
          tf2::transformToEigen(tf_buffer_.lookupTransform(plane_frame, base_frame_, ros::Time(0))));
      problem = checkGroundPlaneAgainst(plane, tf_floor, ground_guard_.max_tf_angle_deg,
                                        ground_guard_.max_tf_height_difference);
    }
    catch (const tf2::TransformException&)
    {
      // tf lost the base frame since canTransform: nothing to compare with
    }
  }
  if (!problem)
    return true;
  bool have_previous;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    have_previous = ground_source_ == "tf" ? bool(last_good_tf_ground_) : bool(ground_);
  }
  problem->detail += have_previous ? "; keeping the last good plane" : "; no good plane yet, so no detection";
  input_guard_->refuse(input, sender, *problem);
  return false;
}

void PeopleDetectorRos::groundCallback(const ros::MessageEvent<const rgbd_people_tracking::GroundPlaneStamped>& event)
{
  const rgbd_people_tracking::GroundPlaneStampedConstPtr& plane = event.getConstMessage();
  input_guard_->received(ground_sub_.getTopic());
  const GroundPlane g = groundPlaneFromMsg(*plane);
  if (!acceptGround(g, plane->header.frame_id, ground_sub_.getTopic(), event.getPublisherName()))
    return;
  std::lock_guard<std::mutex> lock(mutex_);
  ground_ = g;
  ground_frame_ = plane->header.frame_id;
  ROS_INFO("people_detector: ground plane [%.4f %.4f %.4f %.4f] in '%s' (%s)", g.coefficients[0], g.coefficients[1],
           g.coefficients[2], g.coefficients[3], ground_frame_.c_str(), plane->source.c_str());
}

std::optional<GroundPlane> PeopleDetectorRos::currentGround(const std::string& sensor_frame, const ros::Time& stamp)
{
  if (ground_source_ == "tf")
  {
    try
    {
      const GroundPlane plane = groundFromTf(tf_buffer_, sensor_frame, base_frame_, stamp);
      const bool good = acceptGround(plane, sensor_frame, "tf " + base_frame_ + " -> " + sensor_frame, "tf");
      std::lock_guard<std::mutex> lock(mutex_);
      if (good)
        last_good_tf_ground_ = plane;
      return last_good_tf_ground_;
    }
    catch (const tf2::TransformException& e)
    {
      throttle_.warn("no_ground_transform", 5.0,
                     "people_detector: ground_source is tf but %s -> %s is unavailable: "
                     "%s",
                     base_frame_.c_str(), sensor_frame.c_str(), e.what());
      return std::nullopt;
    }
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (ground_ && !ground_frame_.empty() && ground_frame_ != sensor_frame)
    throttle_.warn("ground_frame", 30.0,
                   "people_detector: the ground plane is in '%s' but clouds are in '%s'; "
                   "using it as is",
                   ground_frame_.c_str(), sensor_frame.c_str());
  return ground_;
}

void PeopleDetectorRos::cloudCallback(const RosCloudConstPtr& cloud)
{
  ROS_DEBUG_NAMED("zero_copy", "people_detector: receive cloud %p stamp %lu", static_cast<const void*>(cloud.get()),
                  static_cast<unsigned long>(cloud->header.stamp));
  std::vector<AssembledFrame> ready;
  bool have_camera_info;
  size_t dropped;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ready = assembler_->addCloud(cloud);
    have_camera_info = assembler_->hasCameraInfo();
    dropped = assembler_->takeDroppedClouds();
  }
  if (!have_camera_info)
    throttle_.warn("no_camera_info", 5.0, "people_detector: waiting for camera_info on %s",
                   info_sub_.getTopic().c_str());
  if (dropped > 0)
    throttle_.warn("no_image", 5.0,
                   "people_detector: no RGB image on %s within %.3f s of %zu cloud(s) on %s; "
                   "dropped them",
                   image_sub_.getTopic().c_str(), max_image_delay_, dropped, cloud_sub_.getTopic().c_str());
  processFrames(ready);
}

void PeopleDetectorRos::processFrames(const std::vector<AssembledFrame>& frames)
{
  for (const AssembledFrame& frame : frames)
    processFrame(frame);
}

void PeopleDetectorRos::processFrame(const AssembledFrame& frame)
{
  const RosCloudConstPtr& cloud = frame.cloud;
  if (!detector_ready_)
  {
    throttle_.error("idle", 10.0, "people_detector: idle, the classifier could not be loaded: %s",
                    detector_error_.c_str());
    return;
  }
  const std::optional<GroundPlane> ground =
      currentGround(cloud->header.frame_id, pcl_conversions::fromPCL(cloud->header.stamp));
  if (!ground)
  {
    throttle_.warn("no_ground", 5.0, "people_detector: waiting for a ground plane (ground_source: %s%s)",
                   ground_source_.c_str(), ground_source_ == "topic" ? (", on " + ground_sub_.getTopic()).c_str() : "");
    return;
  }
  DetectedFrame detected;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    detected = detectFrame(*detector_, frame, *ground, tf_buffer_, fixed_frame_, ground_guard_.max_tf_angle_deg);
  }
  // A fixed frame with no floor in it refuses every cloud: an error, counted on /diagnostics.
  if (detected.problem && detected.problem->kind == "fixed_frame_not_level")
    input_guard_->refuse(cloud_sub_.getTopic(), "tf " + fixed_frame_ + " -> " + cloud->header.frame_id,
                         InputProblem{detected.problem->kind, detected.problem->message});
  else if (detected.problem)
    throttle_.warn(detected.problem->kind, 5.0, "people_detector: %s (cloud on %s, image on %s, camera_info on %s)",
                   detected.problem->message.c_str(), cloud_sub_.getTopic().c_str(), image_sub_.getTopic().c_str(),
                   info_sub_.getTopic().c_str());
  if (!detected.detections)
    return;
  ROS_DEBUG_NAMED("zero_copy", "people_detector: publish detections %p stamp %lu",
                  static_cast<const void*>(detected.detections.get()),
                  static_cast<unsigned long>(detected.detections->header.stamp.toNSec()));
  detections_pub_.publish(detected.detections);
}
}  // namespace rgbd_people_tracking
