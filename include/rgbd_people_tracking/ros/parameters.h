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
}  // namespace rgbd_people_tracking
