// Every stage's parameters, read in one place with their defaults and ranges (documented in
// config/*.yaml). The nodelets read them from their private namespace, `track_bag` from the yaml files.
#pragma once

#include "rgbd_people_tracking/detection/people_detector.h"
#include "rgbd_people_tracking/detection/voxel_filter.h"
#include "rgbd_people_tracking/ros/param_reader.h"
#include "rgbd_people_tracking/tracking/tracker.h"

namespace rgbd_people_tracking
{
VoxelFilterParams loadVoxelFilterParams(const ParamReader& params);
PeopleDetectorParams loadPeopleDetectorParams(const ParamReader& params);
TrackerParams loadTrackerParams(const ParamReader& params);
// How long (s) an unseen confirmed track keeps a predicted box in the published tracks.
double loadPredictedBoxTimeout(const ParamReader& params);

// `max_points` / `max_image_pixels`: larger clouds / images and camera_info are refused by the input
// checks (input_validation.h).
uint64_t loadMaxCloudPoints(const ParamReader& params);
uint64_t loadMaxImagePixels(const ParamReader& params);

// `input_timeout`: s an input may stay silent before the stage reports it (InputGuard::watch).
double loadInputTimeout(const ParamReader& params);

// Which ground planes (from the topic, tf or the parameter) the detector accepts.
struct GroundGuardParams
{
  float min_sensor_height = 0.2f, max_sensor_height = 3.0f;  // `sensor_height_range` [min, max] (m)
  float max_tf_angle_deg = 20.0f;                            // `ground_tf_max_angle_deg`
  float max_tf_height_difference = 0.5f;                     // `ground_tf_max_height_difference` (m)
};
GroundGuardParams loadGroundGuardParams(const ParamReader& params);
}  // namespace rgbd_people_tracking
