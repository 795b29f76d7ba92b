// benchmark_detector: times our detector stage by stage against PCL 1.13's
// GroundBasedPeopleDetectionApp on the same frames with the same parameters, single-threaded,
// and prints markdown tables.
#include <pcl/filters/voxel_grid.h>
#include <pcl/people/ground_based_people_detection_app.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <opencv2/core.hpp>
#include <sstream>
#include <time.h>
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
using Clock = std::chrono::steady_clock;
using PclPoint = pcl::PointXYZRGBA;
using PclCloud = pcl::PointCloud<PclPoint>;

const char* const kUsage = "usage: benchmark_detector [--pcd FILE] [--svm FILE] [--ground a,b,c,d] [--repeat N]\n";
const char* const kAbout =
    "  Times our people detector per stage and PCL 1.13's GroundBasedPeopleDetectionApp on the\n"
    "  same frames (the cloud at VGA, and subsampled by 2 and 4 for QVGA and QQVGA), with the\n"
    "  same parameters: voxel 0.06 m, depth 0.5-9 m, height 1.3-2.3 m, width 0.1-8 m, PCL's SVM,\n"
    "  confidence > -1.5; single-threaded. Prints markdown tables (medians, milliseconds). On the VGA\n"
    "  frame also the detection path from images: the voxels straight from the frame's registered\n"
    "  depth image (16UC1 mm) and RGB image, without the XYZRGB cloud, in the same interleaved runs.\n";

double msSince(Clock::time_point start)
{
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// CPU time of this thread: unlike wall time, not inflated by other processes sharing the cores.
double threadCpuMs()
{
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

std::string fixed(double v, int digits = 2)
{
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

std::string dataDir()
{
  const char* env = std::getenv("RGBD_PT_SHARED_DATA");
  return env && *env ? std::string(env) : std::string("../shared/data");
}

std::string directoryOf(const std::string& path)
{
  const std::size_t slash = path.rfind('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

struct Frame
{
  std::string name;
  Cloud::Ptr cloud;
  PclCloud::Ptr pcl_cloud;
  CameraIntrinsics intrinsics;
};

struct StageTimes
{
  std::vector<double> voxel, ground, clustering, subclustering, hog, total, cpu;
  void add(const DetectionTimings& t, double cpu_ms)
  {
    cpu.push_back(cpu_ms);
    voxel.push_back(t.voxel_ms);
    ground.push_back(t.ground_ms);
    clustering.push_back(t.clustering_ms);
    subclustering.push_back(t.subclustering_ms);
    hog.push_back(t.hog_ms);
    total.push_back(t.total_ms);
  }
};

// The people of `a` that have a partner in `b` within 0.15 m (centre to centre), and vice versa.
bool samePeople(const std::vector<Eigen::Vector3f>& a, const std::vector<Eigen::Vector3f>& b)
{
  if (a.size() != b.size())
    return false;
  for (const auto& p : a)
  {
    bool matched = false;
    for (const auto& q : b)
      matched |= (p - q).norm() < 0.15f;
    if (!matched)
      return false;
  }
  return true;
}
}  // namespace

int main(int argc, char** argv)
{
  std::string pcd_path, svm_path, ground_text;
  std::vector<double> ground_values;
  int repeat = 30;
  CommandLine command_line("benchmark_detector", kUsage, kAbout);
  command_line.options.add_options()(
      "pcd", po::value(&pcd_path)->value_name("FILE"),
      "organized XYZRGB cloud (default: $RGBD_PT_SHARED_DATA/five_people.pcd, else ../shared/data/five_people.pcd)")(
      "svm", po::value(&svm_path)->value_name("FILE"),
      "PCL-format SVM (default: trainedLinearSVMForPeopleDetectionWithHOG.yaml beside the cloud)")(
      "ground", po::value(&ground_text)->value_name("a,b,c,d"),
      "floor plane in the camera frame (default: five_people.pcd's, else estimated)")(
      "repeat", po::value(&repeat)->value_name("N")->default_value(30), "timed runs per frame and detector");
  const po::variables_map given = command_line.parse(argc, argv);
  if (given.count("ground"))
    ground_values = command_line.numbers("--ground", ground_text, 4, "a,b,c,d");
  if (repeat < 1 || repeat > 100000)
    command_line.usageError("--repeat needs a whole number from 1 to 100000, got " + std::to_string(repeat));
  if (pcd_path.empty())
    pcd_path = dataDir() + "/five_people.pcd";
  if (svm_path.empty())
    svm_path = directoryOf(pcd_path) + "/trainedLinearSVMForPeopleDetectionWithHOG.yaml";

  // Both detectors single-threaded (PCL's app is; OpenCV could otherwise use its pool).
  cv::setNumThreads(0);
  pcl::console::setVerbosityLevel(pcl::console::L_ERROR);  // PCL's app logs every ground update

  Cloud::Ptr vga;
  try
  {
    vga = loadPcdFile(pcd_path);
    HogClassifier probe(svm_path);
  }
  catch (const std::exception& e)
  {
    std::cerr << "benchmark_detector: " << e.what() << "\n";
    return 1;
  }
  if (vga->height <= 1)
  {
    std::cerr << "benchmark_detector: " << pcd_path << " is not an organized cloud (" << vga->width << "x"
              << vga->height << ")\n";
    return 1;
  }

  GroundPlane ground;
  std::string ground_origin;
  const bool is_five_people = pcd_path.size() >= 15 && pcd_path.substr(pcd_path.size() - 15) == "five_people.pcd";
  if (ground_values.size() == 4)
  {
    ground = GroundPlane(Eigen::Vector4f(float(ground_values[0]), float(ground_values[1]), float(ground_values[2]),
                                         float(ground_values[3])));
    ground_origin = "given";
  }
  else if (is_five_people)
  {
    ground = GroundPlane(Eigen::Vector4f(-0.0103586f, 0.997011f, 0.0765573f, -1.26614f));
    ground_origin = "five_people.pcd's (shared/data/README.md)";
  }
  else if (GroundPlaneEstimator().estimate(*vga, ground))
  {
    ground_origin = "estimated from the cloud";
  }
  if (!ground.valid())
  {
    std::cerr << "benchmark_detector: no floor plane found in " << pcd_path << "; pass --ground a,b,c,d\n";
    return 1;
  }

  std::vector<Frame> frames;
  const CameraIntrinsics vga_intrinsics = kinectIntrinsics(int(vga->width), int(vga->height));
  const char* names[] = {"VGA", "QVGA", "QQVGA"};
  for (int level = 0; level < 3; ++level)
  {
    const int factor = 1 << level;
    Frame f;
    f.cloud.reset(new Cloud(factor == 1 ? *vga : subsampleOrganized(*vga, factor)));
    f.intrinsics = subsampledIntrinsics(vga_intrinsics, factor);
    f.name = std::string(names[level]) + " " + std::to_string(f.cloud->width) + "x" + std::to_string(f.cloud->height);
    f.pcl_cloud.reset(new PclCloud);
    pcl::copyPointCloud(*f.cloud, *f.pcl_cloud);
    frames.push_back(f);
  }

  VoxelFilterParams voxel_params;  // 0.06 m, depth 0.5 to 9 m
  PeopleDetectorParams svm_params;
  svm_params.svm_file = svm_path;
  svm_params.confidence_threshold = kDefaultPclSvmThreshold;
  PeopleDetectorParams opencv_params;  // the default classifier and threshold
  const PeopleDetector svm_detector(svm_params), opencv_detector(opencv_params);

  pcl::people::PersonClassifier<pcl::RGB> pcl_classifier;
  pcl_classifier.loadSVMFromFile(svm_path);

  std::cout << "# Detector benchmark\n\n"
            << "cloud " << pcd_path << ", ground plane " << ground_origin << ": " << ground.coefficients.transpose()
            << "\n"
            << repeat << " timed runs per frame and detector after 3 warm-up runs, medians in ms, wall clock, "
            << "one thread. Ours: whole detectOrganized (voxel filter and the RGB image from the cloud included). "
            << "PCL: GroundBasedPeopleDetectionApp::compute.\n\n";

  std::cout << "| frame | classifier | voxel | ground | clustering | sub-clustering | HOG | total (ours) | "
               "PCL total | PCL / ours | CPU ours | CPU PCL | PCL / ours (CPU) | people (ours) | people (PCL) | "
               "same people |\n"
            << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  struct VoxelRow
  {
    std::string frame;
    double ours = 0, pcl = 0;
    std::size_t ours_voxels = 0, pcl_voxels = 0;
  };
  std::vector<VoxelRow> voxel_rows;

  for (const Frame& f : frames)
  {
    Eigen::Matrix3f k;
    k << float(f.intrinsics.fx), 0, float(f.intrinsics.cx), 0, float(f.intrinsics.fy), float(f.intrinsics.cy), 0, 0, 1;
    pcl::people::GroundBasedPeopleDetectionApp<PclPoint> app;
    app.setVoxelSize(voxel_params.voxel_size);
    app.setFOV(voxel_params.min_depth, voxel_params.max_depth);
    app.setIntrinsics(k);
    app.setClassifier(pcl_classifier);
    app.setPersonClusterLimits(svm_params.min_height, svm_params.max_height, svm_params.min_width,
                               svm_params.max_width);
    app.setMinimumDistanceBetweenHeads(svm_params.heads_minimum_distance);

    StageTimes svm_times, opencv_times;
    std::vector<double> pcl_times, pcl_cpu;
    std::vector<PersonDetection> svm_people, opencv_people;
    // The detection path from images, on the VGA frame: what a driver publishes (the registered
    // depth image in mm and the RGB image) straight to voxels, then detect().
    const bool image_path = &f == &frames.front();
    const cv::Mat depth = image_path ? depthImageFromOrganizedCloud(*f.cloud, CV_16UC1) : cv::Mat();
    const cv::Mat bgr = image_path ? imageFromOrganizedCloud(*f.cloud) : cv::Mat();
    VoxelFilter image_voxel_filter(voxel_params);
    Cloud image_voxels;
    StageTimes svm_image_times, opencv_image_times;
    std::vector<PersonDetection> svm_image_people, opencv_image_people;
    auto detectFromImages = [&](const PeopleDetector& detector, StageTimes& times, bool timed)
    {
      const double cpu_start = threadCpuMs();
      const Clock::time_point start = Clock::now();
      image_voxel_filter.filterDepthImage(depth, f.intrinsics, bgr, image_voxels);
      const double voxel_ms = msSince(start);
      DetectionTimings t;  // detect() fills the other stages
      std::vector<PersonDetection> people = detector.detect(image_voxels, bgr, f.intrinsics, ground, &t);
      t.voxel_ms = voxel_ms;
      t.total_ms = msSince(start);
      if (timed)
        times.add(t, threadCpuMs() - cpu_start);
      return people;
    };
    std::vector<Eigen::Vector3f> pcl_people;
    // Interleaved, so that load from other processes falls on all three alike.
    for (int run = 0; run < repeat + 3; ++run)
    {
      DetectionTimings t;
      double cpu_start = threadCpuMs();
      svm_people = svm_detector.detectOrganized(*f.cloud, f.intrinsics, ground, voxel_params, &t);
      if (run >= 3)
        svm_times.add(t, threadCpuMs() - cpu_start);
      cpu_start = threadCpuMs();
      opencv_people = opencv_detector.detectOrganized(*f.cloud, f.intrinsics, ground, voxel_params, &t);
      if (run >= 3)
        opencv_times.add(t, threadCpuMs() - cpu_start);
      if (image_path)
      {
        svm_image_people = detectFromImages(svm_detector, svm_image_times, run >= 3);
        opencv_image_people = detectFromImages(opencv_detector, opencv_image_times, run >= 3);
      }

      Eigen::VectorXf pcl_ground = ground.coefficients;  // the app refits it in place every frame
      app.setGround(pcl_ground);
      PclCloud::Ptr input = f.pcl_cloud;
      app.setInputCloud(input);
      std::vector<pcl::people::PersonCluster<PclPoint>> clusters;
      cpu_start = threadCpuMs();
      const Clock::time_point start = Clock::now();
      app.compute(clusters);
      if (run >= 3)
      {
        pcl_times.push_back(msSince(start));
        pcl_cpu.push_back(threadCpuMs() - cpu_start);
      }
      pcl_people.clear();
      for (auto& c : clusters)
        if (c.getPersonConfidence() > svm_params.confidence_threshold)
          pcl_people.push_back(c.getTCenter());
    }
    const double pcl_total = median(pcl_times), pcl_cpu_total = median(pcl_cpu);
    auto row = [&](const std::string& classifier, const StageTimes& s, const std::vector<PersonDetection>& people)
    {
      std::vector<Eigen::Vector3f> centres;
      for (const auto& p : people)
        centres.push_back(p.centroid);
      const double total = median(s.total), cpu = median(s.cpu);
      std::cout << "| " << f.name << " | " << classifier << " | " << fixed(median(s.voxel)) << " | "
                << fixed(median(s.ground)) << " | " << fixed(median(s.clustering)) << " | "
                << fixed(median(s.subclustering)) << " | " << fixed(median(s.hog)) << " | " << fixed(total) << " | "
                << fixed(pcl_total) << " | " << fixed(pcl_total / total, 1) << " | " << fixed(cpu) << " | "
                << fixed(pcl_cpu_total) << " | " << fixed(pcl_cpu_total / cpu, 1) << " | " << people.size() << " | "
                << pcl_people.size() << " | " << (samePeople(centres, pcl_people) ? "yes" : "no") << " |\n";
    };
    row("PCL SVM, > " + fixed(svm_params.confidence_threshold, 1), svm_times, svm_people);
    row("OpenCV HOG, > " + fixed(opencv_params.confidence_threshold, 1), opencv_times, opencv_people);
    if (image_path)
    {
      row("PCL SVM, > " + fixed(svm_params.confidence_threshold, 1) + ", from depth image", svm_image_times,
          svm_image_people);
      row("OpenCV HOG, > " + fixed(opencv_params.confidence_threshold, 1) + ", from depth image", opencv_image_times,
          opencv_image_people);
    }

    // The voxel filter alone against pcl::VoxelGrid (as pcl_ros's VoxelGrid nodelet runs it).
    VoxelRow v;
    v.frame = f.name;
    VoxelFilter ours(voxel_params);
    pcl::VoxelGrid<PointT> grid;
    grid.setInputCloud(f.cloud);
    grid.setLeafSize(voxel_params.voxel_size, voxel_params.voxel_size, voxel_params.voxel_size);
    grid.setFilterFieldName("z");
    grid.setFilterLimits(voxel_params.min_depth, voxel_params.max_depth);
    std::vector<double> ours_ms, pcl_ms, image_ms;
    Cloud out;
    VoxelRow image_row;
    image_row.frame = f.name + ", from depth image";
    for (int run = 0; run < repeat + 3; ++run)
    {
      if (image_path)
      {
        const Clock::time_point start = Clock::now();
        ours.filterDepthImage(depth, f.intrinsics, bgr, out);
        if (run >= 3)
          image_ms.push_back(msSince(start));
        image_row.ours_voxels = out.size();
      }
      Clock::time_point start = Clock::now();
      ours.filter(*f.cloud, out);
      if (run >= 3)
        ours_ms.push_back(msSince(start));
      v.ours_voxels = out.size();
      start = Clock::now();
      grid.filter(out);
      if (run >= 3)
        pcl_ms.push_back(msSince(start));
      v.pcl_voxels = out.size();
    }
    v.ours = median(ours_ms);
    v.pcl = median(pcl_ms);
    voxel_rows.push_back(v);
    if (image_path)
    {
      image_row.ours = median(image_ms);
      image_row.pcl = v.pcl;  // pcl::VoxelGrid on the cloud of the same frame
      image_row.pcl_voxels = v.pcl_voxels;
      voxel_rows.push_back(image_row);
    }
  }

  std::cout << "\nvoxel = our voxel filter plus taking the RGB image from the cloud's colours (one pass); "
               "\"from depth image\" rows: the voxels straight from the registered depth image (16UC1 mm) and the "
               "RGB image, without the XYZRGB cloud, in the same interleaved runs (their PCL columns repeat the "
               "frame's PCL run). "
               "CPU = this thread's CPU time (the fair comparison when other processes share the cores).\n\n"
            << "## Voxel filter alone (0.06 m, depth 0.5-9 m)\n\n"
            << "| frame | ours | pcl::VoxelGrid | VoxelGrid / ours | voxels (ours) | voxels (VoxelGrid) |\n"
            << "|---|---|---|---|---|---|\n";
  for (const auto& v : voxel_rows)
    std::cout << "| " << v.frame << " | " << fixed(v.ours) << " | " << fixed(v.pcl) << " | " << fixed(v.pcl / v.ours, 1)
              << " | " << v.ours_voxels << " | " << v.pcl_voxels << " |\n";
  return 0;
}
