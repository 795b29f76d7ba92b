#include "rgbd_people_tracking/ros/parameters.h"

#include <limits>
#include <sstream>

namespace rgbd_people_tracking
{
namespace
{
constexpr Tuning kLive = Tuning::kLive;
constexpr Tuning kStartup = Tuning::kStartup;
constexpr double kIntMax = std::numeric_limits<int>::max();

template <typename P>
ParamEntry<P> optional(ParamEntry<P> entry)
{
  entry.optional = true;
  return entry;
}

template <typename P>
ParamEntry<P> doubleList(std::string name, size_t size, double min_item, double max_item, std::string doc,
                         std::function<ParamValue(const P&)> get, std::function<void(P&, const ParamValue&)> set)
{
  ParamEntry<P> entry;
  entry.name = std::move(name);
  entry.min_value = min_item;
  entry.max_value = max_item;
  entry.doc = std::move(doc);
  entry.list_size = size;
  entry.get = std::move(get);
  entry.set = std::move(set);
  return entry;
}

std::string rangeText(float min_value, float max_value, const char* separator = " to ")
{
  std::ostringstream text;
  text << min_value << separator << max_value;
  return text.str();
}
}  // namespace

const ParamTable<InputLimitParams>& inputLimitParamTable()
{
  using P = InputLimitParams;
  static const ParamTable<P> table = {
      param<P>("max_points", &P::max_points, 1, kIntMax, kStartup,
               "larger clouds are refused with a message (1280x1024 fits)"),
      param<P>("max_image_pixels", &P::max_image_pixels, 1, kIntMax, kStartup,
               "larger images and camera_info sizes are refused"),
      optional(param<P>("input_timeout", &P::input_timeout, 0.1, 3600.0, kStartup,
                        "s an input may stay silent before the stage reports it")),
  };
  return table;
}

InputLimitParams loadInputLimitParams(const ParamReader& params)
{
  return loadParams(inputLimitParamTable(), params);
}
uint64_t loadMaxCloudPoints(const ParamReader& params)
{
  return static_cast<uint64_t>(loadInputLimitParams(params).max_points);
}
uint64_t loadMaxImagePixels(const ParamReader& params)
{
  return static_cast<uint64_t>(loadInputLimitParams(params).max_image_pixels);
}
double loadInputTimeout(const ParamReader& params)
{
  return loadInputLimitParams(params).input_timeout;
}

const ParamTable<VoxelFilterParams>& voxelFilterParamTable()
{
  using P = VoxelFilterParams;
  static const ParamTable<P> table = {
      param<P>("voxel_size", &P::voxel_size, 0.01, 0.5, kLive,
               "voxel edge (m), the detection module's: the people detector follows it"),
      param<P>("min_depth", &P::min_depth, 0.0, 20.0, kLive,
               "points nearer than this along the optical axis are dropped (m)"),
      param<P>("max_depth", &P::max_depth, 0.1, 50.0, kLive,
               "points farther than this are dropped (m); Kinect v1 depth is poor past ~8 m"),
  };
  return table;
}

std::string voxelFilterProblem(const VoxelFilterParams& p)
{
  return p.max_depth > p.min_depth ? "" : "max_depth must exceed min_depth";
}

VoxelFilterParams loadVoxelFilterParams(const ParamReader& params)
{
  VoxelFilterParams p = loadParams(voxelFilterParamTable(), params);
  if (!voxelFilterProblem(p).empty())
  {
    const VoxelFilterParams defaults;
    params.complain("voxel_filter: " + voxelFilterProblem(p) + "; using " +
                    rangeText(defaults.min_depth, defaults.max_depth) + " m");
    p.min_depth = defaults.min_depth;
    p.max_depth = defaults.max_depth;
  }
  return p;
}

const ParamTable<PeopleDetectorNodeParams>& peopleDetectorParamTable()
{
  using P = PeopleDetectorNodeParams;
  static const ParamTable<P> table = []
  {
    ParamTable<P> t = {
        param<P>("fixed_frame", &P::fixed_frame, 0, 0, kStartup,
                 "detections are published in this frame (tf at the cloud's stamp)"),
        param<P>("base_frame", &P::base_frame, 0, 0, kStartup, "z = 0 on the floor; used when ground_source is tf"),
        param<P>("ground_source", &P::ground_source, 0, 0, kStartup,
                 "topic: ground_initialization/output; tf: floor of base_frame; parameter: ground_plane"),
        optional(doubleList<P>(
            "ground_plane", 4, -1e6, 1e6, "with ground_source: parameter, the plane [a, b, c, d] in the sensor frame",
            [](const P& p) { return ParamValue(p.ground_plane); },
            [](P& p, const ParamValue& v) { p.ground_plane = std::get<std::vector<double>>(v); })),
        doubleList<P>(
            "sensor_height_range", 2, 0.0, 20.0, "m: a ground plane putting the sensor outside [min, max] is refused",
            [](const P& p) {
              return ParamValue(std::vector<double>{p.min_sensor_height, p.max_sensor_height});
            },
            [](P& p, const ParamValue& v)
            {
              const auto& range = std::get<std::vector<double>>(v);
              p.min_sensor_height = static_cast<float>(range.at(0));
              p.max_sensor_height = static_cast<float>(range.at(1));
            }),
        param<P>("ground_tf_max_angle_deg", &P::max_tf_angle_deg, 0.0, 90.0, kStartup,
                 "... and one this far from base_frame's floor in tf (when tf has it); also the most "
                 "fixed_frame's z may be from the floor's up (else no detections)"),
        param<P>("ground_tf_max_height_difference", &P::max_tf_height_difference, 0.0, 10.0, kStartup, "m"),
        param<P>("max_image_delay", &P::max_image_delay, 0.0, 1.0, kStartup,
                 "s: how far the RGB image's stamp may be from the cloud's"),
        param<P>("voxel_filter", &P::voxel_filter, 0, 0, kStartup,
                 "the voxel filter (in the sensor namespace) whose voxel_size (pcl/VoxelGrid: leaf_size) the "
                 "detector follows, also when it is reconfigured"),
        param<P>("ground_threshold", &P::ground_threshold, 0.0, 1.0, kStartup,
                 "points within this of the floor are removed (m): two voxels, as PCL"),
        param<P>("refine_ground", &P::refine_ground, 0, 0, kStartup,
                 "refit the plane to each frame's floor points (as PCL does) ..."),
        param<P>("max_ground_change_deg", &P::max_ground_change_deg, 0.0, 90.0, kStartup,
                 "... refusing a refit farther than this from the given plane"),
        param<P>("max_ground_change_m", &P::max_ground_change_m, 0.0, 10.0, kStartup, "m"),
        param<P>("cluster_tolerance", &P::cluster_tolerance, 0.01, 1.0, kLive,
                 "Euclidean clustering tolerance (m), about twice the voxel size"),
        param<P>("min_cluster_points", &P::min_cluster_points, 1, 1000000, kStartup, "at 0.06 m voxels"),
        param<P>("min_fragment_points", &P::min_fragment_points, 1, 1000000, kStartup,
                 "smaller clusters from this size still join the merge of clusters close on the floor (a far "
                 "person's pieces a depth step apart); the merged one needs min_cluster_points"),
        param<P>("max_cluster_points", &P::max_cluster_points, 1, 10000000, kStartup, ""),
        param<P>("min_height", &P::min_height, 0.2, 3.0, kLive, "shortest person (m)"),
        param<P>("max_height", &P::max_height, 0.5, 4.0, kLive, "tallest person (m)"),
        param<P>("min_width", &P::min_width, 0.0, 5.0, kLive, "narrowest person cluster (m)"),
        param<P>("max_width", &P::max_width, 0.1, 20.0, kLive, "widest person cluster before sub-clustering (m)"),
        param<P>("heads_minimum_distance", &P::heads_minimum_distance, 0.05, 2.0, kLive,
                 "closest two heads may be (m)"),
        param<P>("portrait", &P::portrait, 0, 0, kStartup, "sensor mounted vertically (image rotated 90 degrees)"),
        param<P>("svm_file", &P::svm_file, 0, 0, kStartup,
                 "a PCL-format linear SVM yaml instead of OpenCV's default people detector"),
        // After svm_file: its default follows the classifier.
        optional(param<P>("confidence_threshold", &P::confidence_threshold, -10.0, 10.0, kLive,
                          "HOG score a person needs; default -1.0 with OpenCV's classifier, -1.5 with svm_file "
                          "(the two score on different scales)")),
        param<P>("histogram_bins_per_channel", &P::histogram_bins_per_channel, 1, 16, kStartup,
                 "colour histogram sent to the tracker: 4^3 = 64 floats per person"),
        param<P>("max_feet_height", &P::max_feet_height, 0.0, 2.0, kStartup,
                 "fully_visible needs a point of the person this close to the floor (m)"),
        param<P>("reject_floating", &P::reject_floating, 0, 0, kStartup,
                 "drop clusters with no legs while the floor in front of them is in view and nothing nearer "
                 "hides where their legs would be"),
        param<P>("occlusion_aware_hog", &P::occlusion_aware_hog, 0, 0, kStartup,
                 "a candidate whose lower part something nearer hides (a cabinet, a table) is scored on "
                 "the HOG blocks that show it"),
        param<P>("border_aware_hog", &P::border_aware_hog, 0, 0, kStartup,
                 "a candidate whose HOG window the image's left or right border cuts is also scored on the "
                 "blocks inside the image (those outside as neutral), and the better score counts"),
        param<P>("side_occlusion_aware_hog", &P::side_occlusion_aware_hog, 0, 0, kStartup,
                 "a candidate that something nearer hides at its left or right side (a person half behind "
                 "another) is also scored on the blocks that show it (the occluder's as neutral), and the "
                 "better score counts"),
        param<P>("detect_truncated", &P::detect_truncated, 0, 0, kStartup,
                 "people whose head is above the image (close range): a depth-shape check of the trunk "
                 "instead of HOG (truncated_person_check.h)"),
    };
    for (ParamEntry<P>& entry : t)
      if (entry.name == "confidence_threshold")
        entry.default_from = [](const P& p)
        { return ParamValue(double(p.svm_file.empty() ? kDefaultOpenCvHogThreshold : kDefaultPclSvmThreshold)); };
    return t;
  }();
  return table;
}

std::string peopleDetectorProblem(const PeopleDetectorParams& p)
{
  if (p.max_height <= p.min_height)
    return "max_height must exceed min_height";
  if (p.max_width <= p.min_width)
    return "max_width must exceed min_width";
  return "";
}

PeopleDetectorNodeParams loadPeopleDetectorNodeParams(const ParamReader& params, float voxel_size)
{
  if (params.has("voxel_size"))
    params.complain(
        "people_detector: ~voxel_size is not read: the detector takes the voxel filter's voxel_size "
        "(see its voxel_filter parameter)");
  PeopleDetectorNodeParams p = loadParams(peopleDetectorParamTable(), params);
  p.voxel_size = voxel_size;
  const PeopleDetectorNodeParams defaults;
  if (p.max_height <= p.min_height)
  {
    params.complain("people_detector: max_height must exceed min_height; using " +
                    rangeText(defaults.min_height, defaults.max_height) + " m");
    p.min_height = defaults.min_height;
    p.max_height = defaults.max_height;
  }
  if (p.max_width <= p.min_width)
  {
    params.complain("people_detector: max_width must exceed min_width; using " +
                    rangeText(defaults.min_width, defaults.max_width) + " m");
    p.min_width = defaults.min_width;
    p.max_width = defaults.max_width;
  }
  if (p.max_cluster_points < p.min_cluster_points)
  {
    params.complain("people_detector: max_cluster_points must not be below min_cluster_points; swapping them");
    std::swap(p.max_cluster_points, p.min_cluster_points);
  }
  if (p.min_fragment_points > p.min_cluster_points)
  {
    params.complain("people_detector: min_fragment_points must not exceed min_cluster_points; using " +
                    std::to_string(p.min_cluster_points) + " (no smaller pieces)");
    p.min_fragment_points = p.min_cluster_points;
  }
  if (!(p.max_sensor_height > p.min_sensor_height))
  {
    params.complain("people_detector: sensor_height_range must be [min, max] with min < max; using [" +
                    rangeText(defaults.min_sensor_height, defaults.max_sensor_height, ", ") + "]");
    p.min_sensor_height = defaults.min_sensor_height;
    p.max_sensor_height = defaults.max_sensor_height;
  }
  if (p.ground_source != "topic" && p.ground_source != "tf" && p.ground_source != "parameter")
  {
    params.complain("people_detector: ground_source '" + p.ground_source +
                    "' is not one of topic, tf, parameter; using topic");
    p.ground_source = "topic";
  }
  return p;
}

PeopleDetectorParams loadPeopleDetectorParams(const ParamReader& params, float voxel_size)
{
  return loadPeopleDetectorNodeParams(params, voxel_size);
}

const ParamTable<TrackerNodeParams>& trackerParamTable()
{
  using P = TrackerNodeParams;
  static const ParamTable<P> table = {
      param<P>("fixed_frame", &P::fixed_frame, 0, 0, kStartup, "detections must come in this frame"),
      optional(param<P>("image_topic", &P::image_topic, 0, 0, kStartup,
                        "deprecated, remap `image` instead: the image /tracker/image draws on (\"\" for none)")),
      param<P>("trail_length", &P::trail_length, 2, 100000, kStartup, "positions kept per trail in /tracker/markers"),
      param<P>("process_noise_acceleration", &P::process_noise_acceleration, 1e-3, 100.0, kStartup,
               "m/s^2 (UKF, constant velocity on the floor)"),
      param<P>("measurement_noise", &P::measurement_noise, 1e-3, 10.0, kStartup, "m"),
      param<P>("initial_velocity_sigma", &P::initial_velocity_sigma, 1e-3, 100.0, kStartup, "m/s"),
      param<P>("gate_distance", &P::gate_distance, 0.1, 100.0, kLive,
               "squared Mahalanobis gate (chi-square, 2 dof, 99 %) for detection-track association"),
      param<P>("max_association_distance", &P::max_association_distance, 0.01, 100.0, kLive,
               "m: a track never takes a detection farther than this"),
      param<P>("motion_weight", &P::motion_weight, 0.0, 10.0, kLive,
               "weight of the motion term in the joint likelihood"),
      param<P>("appearance_weight", &P::appearance_weight, 0.0, 10.0, kLive,
               "weight of the appearance (online AdaBoost) term"),
      param<P>("detector_weight", &P::detector_weight, 0.0, 10.0, kLive, "weight of the detector-confidence term"),
      param<P>("min_evidence_new_track", &P::min_evidence_new_track, -10.0, 10.0, kLive,
               "evidence (0 at the classifier's threshold, 1 a typical person) an unassociated detection needs to "
               "start a New track"),
      param<P>("min_mean_evidence_to_confirm", &P::min_mean_evidence_to_confirm, -10.0, 10.0, kLive,
               "mean evidence over evidence_window to confirm a New track"),
      param<P>("min_evidence_update", &P::min_evidence_update, -10.0, 10.0, kLive,
               "weaker detections neither move nor keep alive a confirmed track"),
      param<P>("evidence_window", &P::evidence_window, 0.0, 600.0, kStartup,
               "s: a track's mean evidence is taken over its detections this recent"),
      param<P>("min_distance_new_track", &P::min_distance_new_track, 0.0, 10.0, kLive,
               "m: no new track this close to an existing one"),
      param<P>("reidentify_probability", &P::reidentify_probability, 0.5, 1.0, kLive,
               "a confirmed track missing its person takes back a detection outside its gate that its "
               "appearance classifier gives at least this probability (1: never)"),
      param<P>("detections_to_confirm", &P::detections_to_confirm, 1, 1000, kStartup,
               "associated detections before a track leaves New"),
      param<P>("min_detection_rate_to_confirm", &P::min_detection_rate_to_confirm, 0.0, 1.0, kStartup,
               "... in at least this share of its sensor's frames since it started"),
      param<P>("detections_to_confirm_seen_whole", &P::detections_to_confirm_seen_whole, 1, 1000, kStartup,
               "or this many (at that rate), when each showed the whole person scoring like one"),
      param<P>("min_evidence_to_confirm_seen_whole", &P::min_evidence_to_confirm_seen_whole, -10.0, 10.0, kStartup,
               "... evidence each of them needs"),
      param<P>("new_track_timeout", &P::new_track_timeout, 0.01, 600.0, kStartup,
               "s: a New track unseen this long is dropped"),
      param<P>("occluded_after", &P::occluded_after, 0.0, 600.0, kStartup,
               "s unseen before a Visible track is Occluded"),
      param<P>("delete_after", &P::delete_after, 0.1, 3600.0, kLive,
               "s unseen before a track is deleted: a person hidden this long (behind a cabinet) keeps the id"),
      param<P>("max_detection_delay", &P::max_detection_delay, 0.0, 60.0, kStartup,
               "s: older frames than the newest minus this are dropped"),
      param<P>("max_time_jump", &P::max_time_jump, 0.01, 3600.0, kStartup,
               "s: a frame stamped this far ahead of the clock (or behind its sensor's last) may be an outlier"),
      param<P>("time_jump_frames", &P::time_jump_frames, 1, 100, kStartup,
               "consecutive frames of a sensor on a new timeline before it is followed (back: reset)"),
      param<P>("adaboost_weak_classifiers", &P::adaboost_weak_classifiers, 1, 10000, kStartup, "pool size per track"),
      param<P>("adaboost_selectors", &P::adaboost_selectors, 1, 1000, kStartup,
               "weak classifiers in each track's strong classifier"),
      param<P>("adaboost_feature_bank_size", &P::adaboost_feature_bank_size, 1, 100000, kStartup,
               "colour-histogram features computed once per detection"),
      param<P>("adaboost_max_negatives", &P::adaboost_max_negatives, 0, 1000, kStartup,
               "other detections of a frame a track learns from"),
      param<P>("random_seed", &P::random_seed, 0, 1 << 30, kStartup, "features and pools are random but repeatable"),
      param<P>("duplicate_distance", &P::duplicate_distance, 0.0, 5.0, kStartup,
               "m: two detections of one frame closer than this are one person"),
      param<P>("max_abs_coordinate", &P::max_abs_coordinate, 1.0, 1e7, kStartup,
               "m: detections farther from the origin are skipped with a warning"),
      param<P>("max_person_height", &P::max_person_height, 0.5, 10.0, kStartup,
               "m: taller (or negative) detections are skipped with a warning"),
      param<P>("max_detections_per_frame", &P::max_detections_per_frame, 1, 10000, kStartup,
               "more are refused: each track's nearest kept, then the most confident"),
      param<P>("max_tracks", &P::max_tracks, 1, 10000, kStartup, "no new track while this many are alive"),
      param<P>("sensor_timeout", &P::sensor_timeout, 0.05, 3600.0, kStartup,
               "wall-clock s without detections before /diagnostics calls a sensor stale"),
      param<P>("predicted_box_timeout", &P::predicted_box_timeout, 0.0, 3600.0, kStartup,
               "s: a confirmed track unseen this long still gets a (thin) box where it is predicted "
               "(longer while a person seen in front hides it)"),
  };
  return table;
}

std::string trackerProblem(const TrackerParams& p)
{
  return p.delete_after >= p.occluded_after ? "" : "delete_after must not be below occluded_after";
}

TrackerNodeParams loadTrackerNodeParams(const ParamReader& params)
{
  TrackerNodeParams p = loadParams(trackerParamTable(), params);
  if (!trackerProblem(p).empty())
  {
    params.complain("tracker: " + trackerProblem(p) + "; using occluded_after");
    p.delete_after = p.occluded_after;
  }
  return p;
}
}  // namespace rgbd_people_tracking
