// track_bag: the detector and tracker over a recorded bag, frame by frame, with no transport, so
// accuracy figures repeat exactly. Reads each sensor's cloud, RGB image and camera_info, and tf,
// from the bag; writes the tracks in the evaluator's format (architecture.md).
//
//   track_bag BAG --out NAME.tracks.txt [--config DIR] [--camera NS]... [--svm FILE]
//             [--set STAGE.KEY=VALUE]... [--detections FILE] [--quiet]
// --detections FILE writes every detection too, one line each:
//   frame,x,y,height,confidence,evidence,box_x,box_y,box_w,box_h,fully_visible (fixed frame, m).
// STAGE is voxel_filter, people_detector or tracker (the yaml files of config/); e.g.
// --set tracker.appearance_weight=0 for an ablation.
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <ros/package.h>
#include <pcl_conversions/pcl_conversions.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2/buffer_core.h>
#include <tf2/exceptions.h>
#include <tf2_msgs/TFMessage.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "rgbd_people_tracking/common/atomic_file.h"
#include "rgbd_people_tracking/common/command_line.h"
#include "rgbd_people_tracking/ros/frame_pipeline.h"
#include "rgbd_people_tracking/ros/message_conversions.h"
#include "rgbd_people_tracking/ros/parameters.h"

using namespace rgbd_people_tracking;

namespace
{
const char* kUsage =
    "usage: track_bag BAG --out NAME.tracks.txt [--config DIR] [--camera NS]... [--fixed-frame F]\n"
    "                 [--base-frame F] [--svm FILE] [--set STAGE.KEY=VALUE]... [--detections FILE]\n"
    "                 [--quiet]\n";
const char* kAbout =
    "\nRuns the people detector and tracker over a recorded bag, frame by frame, and writes the tracks\n"
    "in the evaluator's format (frame,id,bb_left,bb_top,bb_width,bb_height,confidence,x,y,z).\n\n"
    "  BAG  a bag with <ns>/depth_registered/points, <ns>/rgb/image_color, <ns>/rgb/camera_info\n"
    "       (and /tf, /tf_static)\n";
const char* kExitStatus = "\nExit status: 0 done, 1 the bag or a file cannot be read or written, 2 bad command line.\n";

// A yaml parameter file with command-line overrides applied on top. It remembers which keys the
// loaders asked for, so an override nobody reads (a typo) or one that is not a value of the asked
// type is an error instead of a silent default.
class OverriddenYamlSource : public ParamSource
{
public:
  OverriddenYamlSource(const std::string& path, const std::map<std::string, std::string>& overrides)
      : yaml_(path), overrides_(overrides)
  {
  }
  bool has(const std::string& n) const override { return overrides_.count(n) || yaml_.has(n); }
  bool getDouble(const std::string& n, double& v) const override { return get(n, v) || yaml_.getDouble(n, v); }
  bool getInt(const std::string& n, int& v) const override { return get(n, v) || yaml_.getInt(n, v); }
  bool getBool(const std::string& n, bool& v) const override { return get(n, v) || yaml_.getBool(n, v); }
  bool getString(const std::string& n, std::string& v) const override { return get(n, v) || yaml_.getString(n, v); }
  bool getDoubleList(const std::string& n, std::vector<double>& v) const override
  {
    return get(n, v) || yaml_.getDoubleList(n, v);
  }
  std::string where() const override { return yaml_.where() + " with --set"; }

  // The first problem with the overrides ("" when none): a key no loader read, or a value that is
  // not of the key's type. `stage` names the file's stage in the message.
  std::string overrideProblem(const std::string& stage) const
  {
    for (const auto& [key, value] : overrides_)
    {
      if (!queried_.count(key))
      {
        std::string known;
        for (const std::string& k : queried_)
          known += (known.empty() ? "" : ", ") + k;
        return "--set " + stage + "." + key + ": no such parameter in " + stage + " (known: " + known + ")";
      }
      if (bad_.count(key))
        return "--set " + stage + "." + key + "=" + value + ": not a valid value for " + key;
    }
    return "";
  }

private:
  template <typename T>
  bool get(const std::string& name, T& value) const
  {
    queried_.insert(name);
    const auto it = overrides_.find(name);
    if (it == overrides_.end())
      return false;
    try
    {
      value = YAML::Load(it->second).as<T>();
      bad_.erase(name);  // asked again as another type (an int read as a double) and valid
      return true;
    }
    catch (const YAML::Exception&)
    {
      bad_.insert(name);
      return false;
    }
  }
  YamlParamSource yaml_;
  std::map<std::string, std::string> overrides_;
  mutable std::set<std::string> queried_, bad_;
};

std::string topicNamespace(const std::string& topic, const std::string& suffix)
{
  if (topic.size() <= suffix.size() || topic.compare(topic.size() - suffix.size(), suffix.size(), suffix) != 0)
    return "";
  std::string ns = topic.substr(0, topic.size() - suffix.size());
  return ns;
}
}  // namespace

int main(int argc, char** argv)
{
  std::string bag_path, out_path, detections_path, fixed_frame, base_frame, svm_file, config_dir;
  std::vector<std::string> camera_names, settings;
  bool quiet = false;
  CommandLine command_line("track_bag", kUsage, kAbout, kExitStatus);
  command_line.options.add_options()("out", po::value(&out_path)->value_name("FILE")->required(),
                                     "where to write the tracks (written beside it, then renamed)")(
      "config",
      po::value(&config_dir)
          ->value_name("DIR")
          ->default_value(ros::package::getPath("rgbd_people_tracking") + "/config", "the package's config/"),
      "voxel_filter.yaml, people_detector.yaml, tracker.yaml")(
      "camera", po::value(&camera_names)->value_name("NS")->composing(),
      "only this sensor namespace (repeatable; default: every one in the bag)")(
      "fixed-frame", po::value(&fixed_frame)->value_name("F")->default_value("odom"),
      "frame of the detections and tracks")(
      "base-frame", po::value(&base_frame)->value_name("F")->default_value("base_link"),
      "frame whose z = 0 plane is the floor")("svm", po::value(&svm_file)->value_name("FILE"),
                                              "PCL-format HOG SVM instead of OpenCV's default people detector")(
      "set", po::value(&settings)->value_name("STAGE.KEY=V")->composing(),
      "override one parameter of STAGE (voxel_filter, people_detector, tracker); an unknown key or an invalid "
      "value is an error (exit 2)")(
      "detections", po::value(&detections_path)->value_name("FILE"),
      "also write every detection: frame, x, y, height, confidence, evidence, box (4), fully_visible")(
      "quiet", po::bool_switch(&quiet), "no warnings or progress on stderr");
  command_line.positional("bag", &bag_path);
  command_line.parse(argc, argv);
  if (bag_path.empty())
    command_line.usageError("no bag given");
  std::set<std::string> cameras;
  for (const std::string& name : camera_names)
    cameras.insert("/" + name);
  std::map<std::string, std::map<std::string, std::string>> overrides;
  for (const std::string& kv : settings)
  {
    const size_t dot = kv.find('.'), eq = kv.find('=');
    if (dot == std::string::npos || eq == std::string::npos || eq < dot)
    {
      std::cerr << "track_bag: --set takes STAGE.KEY=VALUE, got '" << kv << "'\n";
      return 2;
    }
    overrides[kv.substr(0, dot)][kv.substr(dot + 1, eq - dot - 1)] = kv.substr(eq + 1);
  }

  // --svm is people_detector.svm_file, given before the parameters are read so that the default
  // confidence_threshold follows the classifier (-1.5 for PCL's SVM, not OpenCV's -1.0).
  if (!svm_file.empty())
    overrides["people_detector"]["svm_file"] = svm_file;
  VoxelFilterParams voxel_params;
  PeopleDetectorParams detector_params;
  TrackerParams tracker_params;
  double predicted_box_timeout = 0.0, max_image_delay = 0.02, max_fixed_frame_tilt_deg = 20.0;
  try
  {
    // A value out of its range is replaced by the default with a complaint; for a value the user gave
    // with --set that is an error (exit 2), not a run with other settings than asked for.
    std::vector<std::string> complaints;
    auto complain = [&complaints](const std::string& m)
    {
      std::cerr << "track_bag: " << m << "\n";
      complaints.push_back(m);
    };
    for (const auto& [stage, keys] : overrides)
      if (stage != "voxel_filter" && stage != "people_detector" && stage != "tracker")
      {
        std::cerr << "track_bag: --set " << stage << "." << keys.begin()->first
                  << ": no such stage (voxel_filter, people_detector or tracker)\n";
        return 2;
      }
    const OverriddenYamlSource voxel_source(config_dir + "/voxel_filter.yaml", overrides["voxel_filter"]);
    const OverriddenYamlSource detector_source(config_dir + "/people_detector.yaml", overrides["people_detector"]);
    const OverriddenYamlSource tracker_source(config_dir + "/tracker.yaml", overrides["tracker"]);
    voxel_params = loadVoxelFilterParams(ParamReader(voxel_source, complain));
    // One voxel size for the module: the detector takes the voxel filter's, as in the live graph.
    const PeopleDetectorNodeParams detector_node_params =
        loadPeopleDetectorNodeParams(ParamReader(detector_source, complain), voxel_params.voxel_size);
    detector_params = detector_node_params;
    max_image_delay = detector_node_params.max_image_delay;  // the pairing bound, as live
    max_fixed_frame_tilt_deg = detector_node_params.max_tf_angle_deg;
    const TrackerNodeParams tracker_node_params = loadTrackerNodeParams(ParamReader(tracker_source, complain));
    tracker_params = tracker_node_params;
    predicted_box_timeout = tracker_node_params.predicted_box_timeout;
    const std::pair<const char*, const OverriddenYamlSource*> stages[] = {
        {"voxel_filter", &voxel_source}, {"people_detector", &detector_source}, {"tracker", &tracker_source}};
    for (const auto& [stage, source] : stages)
    {
      std::string problem = source->overrideProblem(stage);
      for (const auto& [key, value] : overrides[stage])
        for (const std::string& complaint : complaints)
          if (problem.empty() && (complaint.find("Parameter " + key + " (") != std::string::npos ||
                                  complaint.find(": " + key + " ") != std::string::npos))
            problem = "--set " + std::string(stage) + "." + key + "=" + value + " was refused (see above)";
      if (!problem.empty())
      {
        std::cerr << "track_bag: " << problem << "\n";
        return 2;
      }
    }
  }
  catch (const std::exception& e)
  {
    std::cerr << "track_bag: " << e.what() << "\n";
    return 1;
  }

  rosbag::Bag bag;
  try
  {
    bag.open(bag_path, rosbag::bagmode::Read);
  }
  catch (const rosbag::BagException& e)
  {
    std::cerr << "track_bag: cannot open bag " << bag_path << ": " << e.what() << "\n";
    return 1;
  }

  // tf first: the whole bag's transforms in one buffer, so lookups at any stamp succeed.
  rosbag::View whole(bag);
  const ros::Duration length = whole.getEndTime() - whole.getBeginTime();
  tf2::BufferCore tf(length + ros::Duration(10.0));
  std::set<std::string> sensor_namespaces;
  for (const rosbag::ConnectionInfo* c : whole.getConnections())
  {
    const std::string ns = topicNamespace(c->topic, "/depth_registered/points");
    if (!ns.empty() && (cameras.empty() || cameras.count(ns)))
      sensor_namespaces.insert(ns);
  }
  if (sensor_namespaces.empty())
  {
    std::cerr << "track_bag: no <camera>/depth_registered/points topic in " << bag_path << "\n";
    return 1;
  }
  for (const rosbag::MessageInstance& m :
       rosbag::View(bag, rosbag::TopicQuery(std::vector<std::string>{"/tf", "/tf_static"})))
  {
    const tf2_msgs::TFMessage::ConstPtr tfm = m.instantiate<tf2_msgs::TFMessage>();
    if (!tfm)
      continue;
    for (const auto& t : tfm->transforms)
      tf.setTransform(t, "bag", m.getTopic() == "/tf_static");
  }

  std::vector<std::string> topics;
  for (const std::string& ns : sensor_namespaces)
    for (const char* suffix : {"/depth_registered/points", "/rgb/image_color", "/rgb/camera_info"})
      topics.push_back(ns + suffix);

  std::unique_ptr<PeopleDetector> detector;
  try
  {
    detector = std::make_unique<PeopleDetector>(detector_params);
  }
  catch (const std::exception& e)
  {
    std::cerr << "track_bag: " << e.what() << "\n";
    return 1;
  }
  VoxelFilter voxel_filter(voxel_params);
  Tracker tracker(tracker_params);
  tracker.setWarningHandler(
      [quiet](TrackerWarning kind, const std::string& w)
      {
        if (!quiet)
          std::cerr << "track_bag: tracker (" << trackerWarningName(kind) << "): " << w << "\n";
      });
  auto warn = [quiet](const std::string& stage, const FrameProblem& problem)
  {
    if (!quiet)
      std::cerr << "track_bag: " << stage << " (" << problem.kind << "): " << problem.message << "\n";
  };

  std::map<std::pair<size_t, uint32_t>, std::string> track_rows;  // by (frame, id), as write_mot_file sorts
  std::ostringstream detections_out;  // with --detections; both written at the end (writeFileAtomically)

  std::map<std::string, FrameAssembler> assemblers;  // per sensor namespace
  rosbag::View view(bag, rosbag::TopicQuery(topics));
  const size_t total_images = [&]
  {
    size_t n = 0;
    for (const rosbag::ConnectionInfo* c : view.getConnections())
      if (topicNamespace(c->topic, "/rgb/image_color").size())
        n += rosbag::View(bag, rosbag::TopicQuery(c->topic)).size();
    return n;
  }();
  size_t image_count = 0, frames_done = 0;
  std::map<const sensor_msgs::Image*, size_t> image_index;  // frame index of each image in the bag
  DetectionTimings timings_sum;
  BoxesShown boxes_shown;  // the tracker nodelet's state for the boxes of hidden people
  const auto start = std::chrono::steady_clock::now();

  // The nodelets' work on one frame (frame_pipeline.h), with the floor from tf (ground:=tf).
  auto process = [&](const AssembledFrame& frame)
  {
    const ros::Time stamp = pcl_conversions::fromPCL(frame.cloud->header.stamp);
    GroundPlane ground;
    try
    {
      ground = groundFromTf(tf, frame.cloud->header.frame_id, base_frame, stamp);
    }
    catch (const tf2::TransformException& e)
    {
      warn("people_detector", FrameProblem{"no_transform", std::string(e.what()) + "; skipping a frame"});
      return;
    }
    const DetectedFrame detected = detectFrame(*detector, frame, ground, tf, fixed_frame, max_fixed_frame_tilt_deg);
    if (detected.problem)
      warn("people_detector", *detected.problem);
    if (!detected.detections)
      return;
    timings_sum.total_ms += detected.timings.total_ms;
    const size_t frame_index = image_index.at(frame.image.get());
    if (!detections_path.empty())
      for (const Detection& d : detected.detections->detections)
        detections_out << frame_index << ',' << d.bottom.x << ',' << d.bottom.y << ',' << d.height << ','
                       << d.confidence << ',' << d.evidence << ',' << d.box.x_offset << ',' << d.box.y_offset << ','
                       << d.box.width << ',' << d.box.height << ',' << int(d.fully_visible) << '\n';
    const TrackedFrame tracked = trackFrame(tracker, *detected.detections, tf, predicted_box_timeout,
                                            std::numeric_limits<double>::quiet_NaN(), boxes_shown);
    if (tracked.problem)
      warn("tracker", *tracked.problem);
    if (tracked.processed)
      for (TracksFileRow& row : tracksFileRows(*tracked.tracks, frame_index))
        track_rows[{row.frame, row.id}] = std::move(row.line);
    ++frames_done;
    if (!quiet && frames_done % 100 == 0)
    {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::cerr << "track_bag: " << image_count << "/" << total_images << " images, " << frames_done / s
                << " frames/s\n";
    }
  };

  for (const rosbag::MessageInstance& m : view)
  {
    std::string ns;
    std::vector<AssembledFrame> ready;
    auto assembler = [&]() -> FrameAssembler& { return assemblers.try_emplace(ns, max_image_delay).first->second; };
    if (!(ns = topicNamespace(m.getTopic(), "/rgb/camera_info")).empty())
      ready = assembler().setCameraInfo(m.instantiate<sensor_msgs::CameraInfo>());
    else if (!(ns = topicNamespace(m.getTopic(), "/rgb/image_color")).empty())
    {
      const sensor_msgs::Image::ConstPtr image = m.instantiate<sensor_msgs::Image>();
      ++image_count;
      image_index[image.get()] = image->header.seq > 0 ? image->header.seq : image_count;
      ready = assembler().addImage(image);
    }
    else if (!(ns = topicNamespace(m.getTopic(), "/depth_registered/points")).empty())
      ready = assembler().addCloud(voxelize(voxel_filter, *m.instantiate<sensor_msgs::PointCloud2>()));
    for (const AssembledFrame& frame : ready)
      process(frame);
  }
  std::string tracks_text;
  for (const auto& [key, line] : track_rows)
    tracks_text += line;
  std::string write_error;
  if (!writeFileAtomically(out_path, tracks_text, &write_error) ||
      (!detections_path.empty() && !writeFileAtomically(detections_path, detections_out.str(), &write_error)))
  {
    std::cerr << "track_bag: " << write_error << "\n";
    return 1;
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "track_bag: " << frames_done << " frames from " << sensor_namespaces.size() << " sensor(s), "
            << track_rows.size() << " track boxes written to " << out_path << " ("
            << (frames_done ? timings_sum.total_ms / frames_done : 0) << " ms detection per frame, " << s
            << " s in all)\n";
  return 0;
}
