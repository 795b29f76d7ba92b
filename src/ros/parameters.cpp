#include "rgbd_people_tracking/ros/parameters.h"

#include <limits>
#include <sstream>

#include "rgbd_people_tracking/detection/input_validation.h"
#include "rgbd_people_tracking/ros/input_guard.h"

namespace rgbd_people_tracking
{
VoxelFilterParams loadVoxelFilterParams(const ParamReader& params)
{
  VoxelFilterParams p;
  p.voxel_size = params.getDouble("voxel_size", p.voxel_size, 0.005, 1.0);
  p.min_depth = params.getDouble("min_depth", p.min_depth, 0.0, 50.0);
  p.max_depth = params.getDouble("max_depth", p.max_depth, 0.1, 100.0);
  if (p.max_depth <= p.min_depth)
  {
    params.complain("voxel_filter: max_depth must exceed min_depth; using 0.5 to 9.0 m");
    p.min_depth = 0.5f;
    p.max_depth = 9.0f;
  }
  return p;
}

PeopleDetectorParams loadPeopleDetectorParams(const ParamReader& params)
{
  PeopleDetectorParams p;
  p.voxel_size = params.getDouble("voxel_size", p.voxel_size, 0.005, 1.0);
  p.ground_threshold = params.getDouble("ground_threshold", 2.0 * p.voxel_size, 0.0, 1.0);
  p.refine_ground = params.getBool("refine_ground", p.refine_ground);
  p.max_ground_change_deg = params.getDouble("max_ground_change_deg", p.max_ground_change_deg, 0.0, 90.0);
  p.max_ground_change_m = params.getDouble("max_ground_change_m", p.max_ground_change_m, 0.0, 10.0);
  p.cluster_tolerance = params.getDouble("cluster_tolerance", 2.0 * p.voxel_size, 0.01, 2.0);
  p.min_cluster_points = params.getInt("min_cluster_points", p.min_cluster_points, 1, 1000000);
  p.max_cluster_points = params.getInt("max_cluster_points", p.max_cluster_points, 1, 10000000);
  p.min_height = params.getDouble("min_height", p.min_height, 0.1, 4.0);
  p.max_height = params.getDouble("max_height", p.max_height, 0.2, 5.0);
  p.min_width = params.getDouble("min_width", p.min_width, 0.0, 10.0);
  p.max_width = params.getDouble("max_width", p.max_width, 0.05, 20.0);
  p.heads_minimum_distance = params.getDouble("heads_minimum_distance", p.heads_minimum_distance, 0.01, 5.0);
  p.svm_file = params.getString("svm_file", p.svm_file);
  // The two classifiers score on different scales: the default threshold follows the classifier.
  p.confidence_threshold = params.getDouble(
      "confidence_threshold", p.svm_file.empty() ? kDefaultOpenCvHogThreshold : kDefaultPclSvmThreshold, -100.0, 100.0);
  p.portrait = params.getBool("portrait", p.portrait);
  p.histogram_bins_per_channel = params.getInt("histogram_bins_per_channel", p.histogram_bins_per_channel, 1, 16);
  p.max_feet_height = params.getDouble("max_feet_height", p.max_feet_height, 0.0, 2.0);
  p.reject_floating = params.getBool("reject_floating", p.reject_floating);
  p.detect_truncated = params.getBool("detect_truncated", p.detect_truncated);
  if (p.max_height <= p.min_height)
  {
    params.complain("people_detector: max_height must exceed min_height; using 1.3 to 2.3 m");
    p.min_height = 1.3f;
    p.max_height = 2.3f;
  }
  if (p.max_width <= p.min_width)
  {
    params.complain("people_detector: max_width must exceed min_width; using 0.1 to 8.0 m");
    p.min_width = 0.1f;
    p.max_width = 8.0f;
  }
  if (p.max_cluster_points < p.min_cluster_points)
  {
    params.complain("people_detector: max_cluster_points must not be below min_cluster_points; swapping them");
    std::swap(p.max_cluster_points, p.min_cluster_points);
  }
  return p;
}

TrackerParams loadTrackerParams(const ParamReader& params)
{
  TrackerParams p;
  p.process_noise_acceleration = params.getDouble("process_noise_acceleration", p.process_noise_acceleration, 1e-3, 100);
  p.measurement_noise = params.getDouble("measurement_noise", p.measurement_noise, 1e-3, 10);
  p.initial_velocity_sigma = params.getDouble("initial_velocity_sigma", p.initial_velocity_sigma, 1e-3, 100);
  p.gate_distance = params.getDouble("gate_distance", p.gate_distance, 0.1, 1000);
  p.max_association_distance = params.getDouble("max_association_distance", p.max_association_distance, 0.01, 100);
  p.motion_weight = params.getDouble("motion_weight", p.motion_weight, 0, 100);
  p.appearance_weight = params.getDouble("appearance_weight", p.appearance_weight, 0, 100);
  p.detector_weight = params.getDouble("detector_weight", p.detector_weight, 0, 100);
  p.min_evidence_new_track = params.getDouble("min_evidence_new_track", p.min_evidence_new_track, -100, 100);
  p.min_mean_evidence_to_confirm =
      params.getDouble("min_mean_evidence_to_confirm", p.min_mean_evidence_to_confirm, -100, 100);
  p.min_evidence_update = params.getDouble("min_evidence_update", p.min_evidence_update, -100, 100);
  p.evidence_window = params.getDouble("evidence_window", p.evidence_window, 0.0, 600);
  p.min_distance_new_track = params.getDouble("min_distance_new_track", p.min_distance_new_track, 0.0, 10);
  p.detections_to_confirm = params.getInt("detections_to_confirm", p.detections_to_confirm, 1, 1000);
  p.new_track_timeout = params.getDouble("new_track_timeout", p.new_track_timeout, 0.01, 600);
  p.occluded_after = params.getDouble("occluded_after", p.occluded_after, 0.0, 600);
  p.delete_after = params.getDouble("delete_after", p.delete_after, 0.01, 3600);
  p.max_detection_delay = params.getDouble("max_detection_delay", p.max_detection_delay, 0.0, 60);
  p.max_time_jump = params.getDouble("max_time_jump", p.max_time_jump, 0.01, 3600);
  p.time_jump_frames = params.getInt("time_jump_frames", p.time_jump_frames, 1, 100);
  p.max_detections_per_frame = params.getInt("max_detections_per_frame", p.max_detections_per_frame, 1, 10000);
  p.max_tracks = params.getInt("max_tracks", p.max_tracks, 1, 10000);
  p.adaboost_weak_classifiers = params.getInt("adaboost_weak_classifiers", p.adaboost_weak_classifiers, 1, 10000);
  p.adaboost_selectors = params.getInt("adaboost_selectors", p.adaboost_selectors, 1, 1000);
  p.adaboost_feature_bank_size = params.getInt("adaboost_feature_bank_size", p.adaboost_feature_bank_size, 1, 100000);
  p.adaboost_max_negatives = params.getInt("adaboost_max_negatives", p.adaboost_max_negatives, 0, 1000);
  p.random_seed = static_cast<unsigned>(params.getInt("random_seed", static_cast<int>(p.random_seed), 0, 1 << 30));
  p.duplicate_distance = params.getDouble("duplicate_distance", p.duplicate_distance, 0.0, 5);
  p.max_abs_coordinate = params.getDouble("max_abs_coordinate", p.max_abs_coordinate, 1, 1e7);
  p.max_person_height = params.getDouble("max_person_height", p.max_person_height, 0.5, 10);
  if (p.delete_after < p.occluded_after)
  {
    params.complain("tracker: delete_after must not be below occluded_after; using occluded_after");
    p.delete_after = p.occluded_after;
  }
  return p;
}
double loadPredictedBoxTimeout(const ParamReader& params)
{
  return params.getDouble("predicted_box_timeout", 0.6, 0.0, 3600.0);
}

uint64_t loadMaxCloudPoints(const ParamReader& params)
{
  return static_cast<uint64_t>(
      params.getInt("max_points", static_cast<int>(kDefaultMaxCloudPoints), 1, std::numeric_limits<int>::max()));
}

uint64_t loadMaxImagePixels(const ParamReader& params)
{
  return static_cast<uint64_t>(params.getInt("max_image_pixels", static_cast<int>(kDefaultMaxImagePixels), 1,
                                             std::numeric_limits<int>::max()));
}

double loadInputTimeout(const ParamReader& params)
{
  return params.getDouble("input_timeout", kDefaultInputTimeout, 0.1, 3600.0);
}

GroundGuardParams loadGroundGuardParams(const ParamReader& params)
{
  GroundGuardParams p;
  const std::vector<double> range = params.getDoubleList("sensor_height_range", 2);
  if (range.size() == 2 && range[0] >= 0.0 && range[1] > range[0])
  {
    p.min_sensor_height = static_cast<float>(range[0]);
    p.max_sensor_height = static_cast<float>(range[1]);
  }
  else if (!range.empty())
    params.complain("people_detector: sensor_height_range must be [min, max] with 0 <= min < max; using [0.2, 3.0]");
  p.max_tf_angle_deg = params.getDouble("ground_tf_max_angle_deg", p.max_tf_angle_deg, 0.0, 90.0);
  p.max_tf_height_difference =
      params.getDouble("ground_tf_max_height_difference", p.max_tf_height_difference, 0.0, 10.0);
  return p;
}
}  // namespace rgbd_people_tracking
