// ROS side of the people detector: voxel cloud + RGB image + camera_info + ground plane in, a
// DetectionArray in the fixed frame out on `detections` (tf at the cloud's stamp). The per-frame
// work is frame_pipeline.h's, as in track_bag; this adds the subscriptions, tf and the ground source.
#pragma once

#include <dynamic_reconfigure/Config.h>
#include <memory>
#include <mutex>
#include <optional>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/message_filter.h>
#include <tf2_ros/transform_listener.h>

#include "rgbd_people_tracking/GroundPlaneStamped.h"
#include "rgbd_people_tracking/PeopleDetectorConfig.h"
#include "rgbd_people_tracking/detection/people_detector.h"
#include "rgbd_people_tracking/ros/cloud_types.h"
#include "rgbd_people_tracking/ros/frame_pipeline.h"
#include "rgbd_people_tracking/ros/input_guard.h"
#include "rgbd_people_tracking/ros/log_throttle.h"
#include "rgbd_people_tracking/ros/parameters.h"
#include "rgbd_people_tracking/ros/reconfigure_forwarder.h"

namespace rgbd_people_tracking
{
class PeopleDetectorRos
{
public:
  // Topics relative to `nh` (the sensor namespace): voxel_grid/output, rgb/image_color,
  // rgb/camera_info, ground_initialization/output; publishes `detections` (remapped to
  // /detector/output by launch/detection_module.launch).
  PeopleDetectorRos(ros::NodeHandle nh, ros::NodeHandle private_nh);

private:
  void cloudCallback(const RosCloudConstPtr& cloud);
  void imageCallback(const ros::MessageEvent<const sensor_msgs::Image>& event);
  void cameraInfoCallback(const ros::MessageEvent<const sensor_msgs::CameraInfo>& event);
  void groundCallback(const ros::MessageEvent<const rgbd_people_tracking::GroundPlaneStamped>& event);
  // The ground guard: a plane is refused (naming `input` and `sender`) when it puts the sensor
  // outside sensor_height_range or disagrees with the base frame's floor in tf (when tf has it).
  bool acceptGround(const GroundPlane& plane, const std::string& plane_frame, const std::string& input,
                    const std::string& sender);
  // Live parameters from dynamic_reconfigure: those in use afterwards.
  PeopleDetectorNodeParams reconfigure(const PeopleDetectorNodeParams& requested,
                                       const PeopleDetectorNodeParams& previous);
  // The voxel filter's voxel size (~voxel_filter, in the sensor namespace), which the detector follows.
  float initialVoxelSize() const;
  void voxelFilterCallback(const dynamic_reconfigure::Config& config);
  void processFrames(const std::vector<AssembledFrame>& frames);
  void processFrame(const AssembledFrame& frame);  // detects and publishes (frame_pipeline.h)
  std::optional<GroundPlane> currentGround(const std::string& sensor_frame, const ros::Time& stamp);

  ros::NodeHandle nh_, private_nh_;
  std::string fixed_frame_, base_frame_, ground_source_;
  double max_image_delay_ = 0.02;
  bool detector_ready_ = false;
  std::string detector_error_;

  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  std::shared_ptr<InputGuard> input_guard_;  // checks every incoming message; /diagnostics
  GroundGuardParams ground_guard_;
  LogThrottle throttle_;  // this instance's warnings, throttled per kind
  std::unique_ptr<tf2_ros::MessageFilter<Cloud>> tf_filter_;
  ros::Subscriber cloud_sub_, image_sub_, info_sub_, ground_sub_;
  ros::Publisher detections_pub_;
  std::unique_ptr<ReconfigureForwarder<PeopleDetectorConfig, PeopleDetectorNodeParams>> reconfigure_;
  ros::Subscriber voxel_filter_sub_;  // the voxel filter's dynamic_reconfigure updates

  std::mutex mutex_;
  std::unique_ptr<PeopleDetector> detector_;
  PeopleDetectorNodeParams params_;
  std::optional<FrameAssembler> assembler_;  // the cloud/image pairing (max_image_delay)
  std::optional<GroundPlane> ground_;
  std::optional<GroundPlane> last_good_tf_ground_;  // ground_source tf: kept when tf gives an absurd floor
  std::string ground_frame_;
};
}  // namespace rgbd_people_tracking
