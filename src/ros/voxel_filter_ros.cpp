#include "rgbd_people_tracking/ros/voxel_filter_ros.h"

#include <pcl/console/print.h>
#include <pcl_conversions/pcl_conversions.h>
#include <pcl_ros/point_cloud.h>

#include "rgbd_people_tracking/ros/parameters.h"

namespace rgbd_people_tracking
{
VoxelFilterRos::VoxelFilterRos(ros::NodeHandle nh, ros::NodeHandle private_nh) : nh_(nh), private_nh_(private_nh)
{
  reconfigure_ = std::make_unique<VoxelFilterReconfigure>(private_nh_, filter_, mutex_, "voxel_filter");
  input_guard_ = loadInputGuard(private_nh_);
  input_guard_->publishDiagnostics(nh_);
  pcl::console::setVerbosityLevel(pcl::console::L_ERROR);  // the missing-field case is reported above
  output_pub_ = private_nh_.advertise<Cloud>("output", 1);
  cloud_sub_ = private_nh_.subscribe("input", 1, &VoxelFilterRos::cloudCallback, this);
  input_guard_->watch(cloud_sub_.getTopic(), "sensor_msgs/PointCloud2");
}

void VoxelFilterRos::cloudCallback(const ros::MessageEvent<const sensor_msgs::PointCloud2>& event)
{
  // The input arrives serialized (driver, bag, depth_image_proc), so checking its layout before
  // the conversion costs nothing; the output goes on as a shared pointer.
  const sensor_msgs::PointCloud2ConstPtr& message = event.getConstMessage();
  input_guard_->received(cloud_sub_.getTopic());
  if (!input_guard_->accept(*message, cloud_sub_.getTopic(), event.getPublisherName()))
    return;
  bool has_rgb = false;
  for (const sensor_msgs::PointField& f : message->fields)
    has_rgb = has_rgb || f.name == "rgb" || f.name == "rgba";
  if (!has_rgb)
    throttle_.warn("no_rgb", 30.0,
                   "voxel_filter: the cloud on %s has no rgb field; the voxels are black (the "
                   "detector takes colours from the RGB image)",
                   cloud_sub_.getTopic().c_str());
  Cloud converted;
  pcl::fromROSMsg(*message, converted);
  const Cloud* cloud = &converted;
  if (cloud->empty())
    throttle_.warn("empty", 5.0, "voxel_filter: received an empty cloud on %s (frame '%s'); publishing an empty one",
                   cloud_sub_.getTopic().c_str(), message->header.frame_id.c_str());
  else if (!cloud->isOrganized())
    throttle_.warn("unorganized", 30.0,
                   "voxel_filter: the cloud on %s is not organized (%ux%u); filtering it "
                   "anyway, more slowly",
                   cloud_sub_.getTopic().c_str(), cloud->width, cloud->height);
  RosCloudPtr output(new Cloud);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    filter_.filter(*cloud, *output);
  }
  output->header = pcl_conversions::toPCL(message->header);
  // The architecture benchmark enables this logger to show that a nodelet in the same manager receives
  // this very object (the same address), i.e. that no copy happens between nodelets.
  ROS_DEBUG_NAMED("zero_copy", "voxel_filter: publish cloud %p stamp %lu", static_cast<const void*>(output.get()),
                  static_cast<unsigned long>(output->header.stamp));
  if (!cloud->empty() && output->empty())
    throttle_.warn("no_point_in_range", 5.0, "voxel_filter: no finite point within %.1f to %.1f m in the cloud on %s",
                   filter_.params().min_depth, filter_.params().max_depth, cloud_sub_.getTopic().c_str());
  output_pub_.publish(output);
}
}  // namespace rgbd_people_tracking
