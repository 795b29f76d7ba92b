// detect_cloud: the people detector on one organized .pcd file, without a running ROS graph.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "rgbd_people_tracking/common/statistics.h"
#include "rgbd_people_tracking/common/command_line.h"
#include "rgbd_people_tracking/detection/cloud_io.h"
#include "rgbd_people_tracking/detection/ground_plane_estimator.h"
#include "rgbd_people_tracking/detection/hog_classifier.h"
#include "rgbd_people_tracking/detection/people_detector.h"

using namespace rgbd_people_tracking;

namespace
{
const char* const kUsage =
    "usage: detect_cloud CLOUD.pcd [--ground a,b,c,d] [--svm FILE] [--threshold T] [--repeat N]\n"
    "                    [--intrinsics fx,fy,cx,cy] [--portrait] [--all]\n";
const char* const kAbout =
    "  Runs the people detector on an organized XYZRGB cloud (camera optical frame) and prints one\n"
    "  line per person, then the median time of each stage over the runs.\n";

}  // namespace

int main(int argc, char** argv)
{
  std::string cloud_path, svm_path, ground_text, intrinsics_text;
  std::vector<double> ground_values, intrinsics_values;
  double threshold = NAN;
  int repeat = 1;
  bool portrait = false, show_all = false;
  CommandLine command_line("detect_cloud", kUsage, kAbout);
  command_line.options.add_options()(
      "ground", po::value(&ground_text)->value_name("a,b,c,d"),
      "floor plane a*x + b*y + c*z + d = 0 in the cloud's frame (default: estimated from the cloud by RANSAC)")(
      "svm", po::value(&svm_path)->value_name("FILE"),
      "PCL-format linear SVM yaml (default: OpenCV's built-in people detector)")(
      "threshold", po::value(&threshold)->value_name("T"),
      "HOG confidence a person needs (default: -1.0 with OpenCV's detector, -1.5 with a PCL SVM)")(
      "repeat", po::value(&repeat)->value_name("N")->default_value(1), "runs to time (1 to 100000)")(
      "intrinsics", po::value(&intrinsics_text)->value_name("fx,fy,cx,cy"),
      "of the RGB camera (default: Kinect v1, fx = fy = 525 at 640x480, scaled)")(
      "portrait", po::bool_switch(&portrait), "the sensor is mounted on its side (image rotated 90 degrees)")(
      "all", po::bool_switch(&show_all), "also list the candidates below the threshold");
  command_line.positional("cloud", &cloud_path);
  const po::variables_map given = command_line.parse(argc, argv);
  if (cloud_path.empty())
    command_line.usageError("no cloud given");
  if (given.count("ground"))
    ground_values = command_line.numbers("--ground", ground_text, 4, "a,b,c,d");
  if (given.count("intrinsics"))
    intrinsics_values = command_line.numbers("--intrinsics", intrinsics_text, 4, "fx,fy,cx,cy");
  if (given.count("threshold") && !std::isfinite(threshold))
    command_line.usageError("--threshold needs a finite number");
  if (repeat < 1 || repeat > 100000)
    command_line.usageError("--repeat needs a whole number from 1 to 100000, got " + std::to_string(repeat));

  try
  {
    const Cloud::Ptr cloud = loadPcdFile(cloud_path);
    const CloudSummary summary = summarize(*cloud);
    if (cloud->height <= 1)
    {
      std::cerr << "detect_cloud: " << cloud_path << " is not organized (" << cloud->width << "x" << cloud->height
                << " points); the detector needs the sensor's width x height cloud to see the image\n";
      return 1;
    }
    CameraIntrinsics intrinsics = kinectIntrinsics(int(cloud->width), int(cloud->height));
    if (!intrinsics_values.empty())
    {
      intrinsics.fx = intrinsics_values[0];
      intrinsics.fy = intrinsics_values[1];
      intrinsics.cx = intrinsics_values[2];
      intrinsics.cy = intrinsics_values[3];
    }
    std::cout << std::fixed << std::setprecision(3);
    std::cout << "cloud: " << cloud_path << " (" << cloud->width << "x" << cloud->height << ", " << summary.finite
              << " finite points" << (summary.has_colour ? "" : ", no colour") << ")\n";
    std::cout << "intrinsics: fx " << intrinsics.fx << " fy " << intrinsics.fy << " cx " << intrinsics.cx << " cy "
              << intrinsics.cy << "\n";

    GroundPlane ground;
    if (!ground_values.empty())
    {
      ground = GroundPlane(Eigen::Vector4f(float(ground_values[0]), float(ground_values[1]), float(ground_values[2]),
                                           float(ground_values[3])));
      if (!ground.valid())
      {
        std::cerr << "detect_cloud: --ground " << ground.coefficients.transpose()
                  << " is not a plane (its normal a,b,c is zero)\n";
        return 2;
      }
      std::cout << "ground plane (given): " << ground.coefficients.transpose() << "\n";
    }
    else
    {
      // Landscape: up is -y in the optical frame. Portrait: +x or -x, whichever floor fits better.
      std::vector<Eigen::Vector3f> up_priors{Eigen::Vector3f(0, -1, 0)};
      if (portrait)
        up_priors = {Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(-1, 0, 0)};
      int inliers = 0;
      for (const Eigen::Vector3f& up : up_priors)
      {
        GroundPlaneEstimatorParams estimator_params;
        estimator_params.up_prior = up;
        GroundPlane candidate;
        int support = 0;
        if (GroundPlaneEstimator(estimator_params).estimate(*cloud, candidate, &support) && support > inliers)
        {
          ground = candidate;
          inliers = support;
        }
      }
      if (inliers == 0)
      {
        std::cerr << "detect_cloud: found no floor plane in " << cloud_path << " (a plane below the sensor, "
                  << (portrait ? "its normal near +x or -x" : "its normal near -y") << "); pass --ground a,b,c,d\n";
        return 1;
      }
      std::cout << "ground plane (estimated, " << inliers << " inliers): " << ground.coefficients.transpose()
                << "  (sensor " << ground.heightAbove(Eigen::Vector3f::Zero()) << " m above it)\n";
    }

    PeopleDetectorParams params;
    params.svm_file = svm_path;
    params.portrait = portrait;
    params.keep_rejected = true;  // filtered below, so --all can show them
    params.confidence_threshold = std::isfinite(threshold)
                                      ? float(threshold)
                                      : (svm_path.empty() ? kDefaultOpenCvHogThreshold : kDefaultPclSvmThreshold);
    const PeopleDetector detector(params);
    std::cout << "classifier: " << detector.classifier().name() << (svm_path.empty() ? "" : " (" + svm_path + ")")
              << ", threshold " << params.confidence_threshold << "\n";

    std::vector<PersonDetection> people;
    DetectionReport report;
    std::vector<double> voxel, ground_ms, clustering, subclustering, hog, total;
    for (int run = 0; run < repeat; ++run)
    {
      DetectionTimings t;
      people = detector.detectOrganized(*cloud, intrinsics, ground, VoxelFilterParams(), &t, &report);
      voxel.push_back(t.voxel_ms);
      ground_ms.push_back(t.ground_ms);
      clustering.push_back(t.clustering_ms);
      subclustering.push_back(t.subclustering_ms);
      hog.push_back(t.hog_ms);
      total.push_back(t.total_ms);
    }
    if (report.status != DetectionStatus::kOk)
    {
      std::cerr << "detect_cloud: " << cloud_path << ": " << report.reason << "\n";
      return 1;
    }
    const auto accepted =
        std::count_if(people.begin(), people.end(),
                      [&](const PersonDetection& p) { return p.confidence > params.confidence_threshold; });
    std::cout << accepted << (accepted == 1 ? " person" : " people") << " (" << report.candidates << " candidates from "
              << report.clusters << " clusters";
    if (report.floating > 0)
      std::cout << ", " << report.floating << " without legs in plain view dropped";
    std::cout << ")\n";
    std::cout << "#   x       y       z      height  confidence  box x,y,w,h        visible\n";
    int shown = 0;
    for (const PersonDetection& p : people)
    {
      const bool above = p.confidence > params.confidence_threshold;
      if (!above && !show_all)
        continue;
      std::ostringstream box;
      box << p.box.x << "," << p.box.y << "," << p.box.width << "," << p.box.height;
      std::cout << std::left << std::setw(4) << (above ? std::to_string(++shown) : std::string("-")) << std::right
                << std::setw(6) << p.centroid.x() << "  " << std::setw(6) << p.centroid.y() << "  " << std::setw(6)
                << p.centroid.z() << "  " << std::setw(6) << p.height << "  " << std::setw(10) << p.confidence << "  "
                << std::left << std::setw(18) << box.str() << " " << (p.fully_visible ? "full" : "partly")
                << (above ? "" : "  (below threshold)") << std::right << "\n";
    }
    std::cout << std::setprecision(2) << "median time over " << repeat << (repeat == 1 ? " run" : " runs")
              << " (ms): voxel " << median(voxel) << ", ground " << median(ground_ms) << ", clustering "
              << median(clustering) << ", sub-clustering " << median(subclustering) << ", HOG " << median(hog)
              << ", total " << median(total) << "\n";
  }
  catch (const std::exception& e)
  {
    std::cerr << "detect_cloud: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
