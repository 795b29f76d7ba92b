// Every stage's parameters, one table per stage (parameter_table.h): the nodelets read them from
// their private namespace, `track_bag` from the yaml files of config/ (which list them with their
// defaults); docs/parameters.md is printed from the tables (`rosrun rgbd_people_tracking print_params`).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rgbd_people_tracking/detection/input_validation.h"
#include "rgbd_people_tracking/detection/people_detector.h"
#include "rgbd_people_tracking/detection/voxel_filter.h"
#include "rgbd_people_tracking/ros/input_guard.h"
#include "rgbd_people_tracking/ros/param_reader.h"
#include "rgbd_people_tracking/ros/parameter_table.h"
#include "rgbd_people_tracking/tracking/tracker.h"

namespace rgbd_people_tracking
{
// Checks of every stage's input (InputGuard): larger clouds / images and camera_info are refused
// (input_validation.h); an input silent for input_timeout s is reported.
struct InputLimitParams
{
  int max_points = static_cast<int>(kDefaultMaxCloudPoints);
  int max_image_pixels = static_cast<int>(kDefaultMaxImagePixels);
  double input_timeout = kDefaultInputTimeout;
};
const ParamTable<InputLimitParams>& inputLimitParamTable();
InputLimitParams loadInputLimitParams(const ParamReader& params);
uint64_t loadMaxCloudPoints(const ParamReader& params);
uint64_t loadMaxImagePixels(const ParamReader& params);
double loadInputTimeout(const ParamReader& params);

// The voxel filter's parameters are its core's. Its voxel_size is the detection module's: the
// detector follows it (PeopleDetectorNodeParams::voxel_filter).
const ParamTable<VoxelFilterParams>& voxelFilterParamTable();
VoxelFilterParams loadVoxelFilterParams(const ParamReader& params);
// Why these parameters cannot be used together ("" when they can).
std::string voxelFilterProblem(const VoxelFilterParams& p);

// Which ground planes (from the topic, tf or the parameter) the detector accepts.
struct GroundGuardParams
{
  float min_sensor_height = 0.2f, max_sensor_height = 3.0f;  // `sensor_height_range` [min, max] (m)
  float max_tf_angle_deg = 20.0f;                            // `ground_tf_max_angle_deg`
  float max_tf_height_difference = 0.5f;                     // `ground_tf_max_height_difference` (m)
};

struct PeopleDetectorNodeParams : PeopleDetectorParams, GroundGuardParams
{
  std::string fixed_frame = "odom";
  std::string base_frame = "base_link";
  std::string ground_source = "topic";      // topic, tf or parameter
  std::vector<double> ground_plane;         // [a, b, c, d] with ground_source: parameter
  double max_image_delay = 0.02;            // s
  std::string voxel_filter = "voxel_grid";  // whose voxel_size (or pcl/VoxelGrid's leaf_size) is followed
};
const ParamTable<PeopleDetectorNodeParams>& peopleDetectorParamTable();
// `voxel_size`: the voxel filter's (the detector has none of its own).
PeopleDetectorNodeParams loadPeopleDetectorNodeParams(const ParamReader& params, float voxel_size);
PeopleDetectorParams loadPeopleDetectorParams(const ParamReader& params, float voxel_size);
std::string peopleDetectorProblem(const PeopleDetectorParams& p);

struct TrackerNodeParams : TrackerParams
{
  std::string fixed_frame = "odom";
  std::string image_topic = "image";
  int trail_length = 60;
  double sensor_timeout = 1.0;         // wall-clock s without detections before a sensor is called stale
  double predicted_box_timeout = 0.6;  // s an unseen confirmed track keeps a predicted box
};
const ParamTable<TrackerNodeParams>& trackerParamTable();
TrackerNodeParams loadTrackerNodeParams(const ParamReader& params);
std::string trackerProblem(const TrackerParams& p);
}  // namespace rgbd_people_tracking
