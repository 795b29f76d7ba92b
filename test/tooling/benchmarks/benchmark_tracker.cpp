// Tracker update time per frame against the number of people in view, on one core.
//
//   rosrun rgbd_people_tracking benchmark_tracker [--people 1,5,10,50] [--frames 900]
//       [--appearance-weight W] [--weak-classifiers N] [--selectors N]
//
// People random-walk in a square that grows with their number (about 4 m^2 each) at up to 1.5 m/s,
// seen by one 30 Hz sensor with 3 cm position noise, 5 % missed detections and a colour histogram of
// 4^3 bins from their clothes. Frames are generated first; only Tracker::processFrame plus
// Tracker::tracks (what the ROS wrapper calls per frame) are timed, as the thread's CPU time (so
// other processes sharing the core do not inflate it) and as wall-clock time. The first second
// (track creation) is excluded. Prints a markdown table of median and 95th percentile microseconds.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <sstream>
#include <string>
#include <time.h>
#include <vector>

#ifdef __linux__
#include <sched.h>
#endif

#include "rgbd_people_tracking/common/command_line.h"
#include "rgbd_people_tracking/tracking/tracker.h"

using namespace rgbd_people_tracking;

namespace
{
constexpr int kBins = 4;
constexpr double kRate = 30.0;

struct Frame
{
  double stamp;
  std::vector<TrackerDetection> detections;
};

struct Walker
{
  Eigen::Vector2d position, velocity;
  Eigen::Vector3d shirt, trousers;
};

std::vector<float> histogram(std::mt19937& random, const Walker& w)
{
  std::normal_distribution<double> noise(0.0, 0.07);
  std::uniform_real_distribution<double> part(0.0, 1.0);
  const Eigen::Vector3d skin(0.85, 0.65, 0.55);
  std::vector<float> h(kBins * kBins * kBins, 0.0f);
  const int pixels = 200;
  for (int p = 0; p < pixels; ++p)
  {
    const double u = part(random);
    const Eigen::Vector3d& base = u < 0.55 ? w.shirt : (u < 0.9 ? w.trousers : skin);
    int index = 0;
    for (int c = 0; c < 3; ++c)
      index = index * kBins + static_cast<int>(std::min(std::max(base[c] + noise(random), 0.0), 0.999) * kBins);
    h[index] += 1.0f / pixels;
  }
  return h;
}

std::vector<Frame> simulate(int people, int frames, unsigned seed)
{
  std::mt19937 random(seed);
  const double side = 2.0 * std::sqrt(static_cast<double>(people)) + 2.0;
  std::uniform_real_distribution<double> where(0.0, side), colour(0.0, 1.0), chance(0.0, 1.0);
  std::normal_distribution<double> accel(0.0, 0.5), noise(0.0, 0.03);
  std::vector<Walker> walkers(people);
  for (Walker& w : walkers)
  {
    w.position = Eigen::Vector2d(where(random), where(random));
    w.velocity = Eigen::Vector2d(accel(random), accel(random));
    w.shirt = Eigen::Vector3d(colour(random), colour(random), colour(random));
    w.trousers = Eigen::Vector3d(colour(random), colour(random), colour(random));
  }
  std::vector<Frame> result(frames);
  const double dt = 1.0 / kRate;
  for (int k = 0; k < frames; ++k)
  {
    Frame& frame = result[k];
    frame.stamp = 1000.0 + k * dt;
    for (Walker& w : walkers)
    {
      w.velocity += dt * Eigen::Vector2d(accel(random), accel(random));
      if (w.velocity.norm() > 1.5)
        w.velocity *= 1.5 / w.velocity.norm();
      w.position += dt * w.velocity;
      for (int axis = 0; axis < 2; ++axis)
        if (w.position[axis] < 0.0 || w.position[axis] > side)
          w.velocity[axis] = -w.velocity[axis];
      if (chance(random) < 0.05)
        continue;
      TrackerDetection d;
      d.stamp = frame.stamp;
      d.sensor_frame = "camera_rgb_optical_frame";
      d.position = w.position + Eigen::Vector2d(noise(random), noise(random));
      d.height = 1.75;
      d.distance = 4.0;
      d.confidence = 1.5;
      d.evidence = 1.0;
      d.color_histogram = histogram(random, w);
      frame.detections.push_back(std::move(d));
    }
  }
  return result;
}

double threadCpuMicroseconds()
{
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e6 + t.tv_nsec * 1e-3;
}

double percentile(std::vector<double> values, double fraction)
{
  if (values.empty())
    return 0.0;
  std::sort(values.begin(), values.end());
  const size_t index =
      std::min(values.size() - 1, static_cast<size_t>(std::floor(fraction * (values.size() - 1) + 0.5)));
  return values[index];
}

const char* kUsage =
    "usage: benchmark_tracker [--people 1,5,10,50] [--frames 900] [--appearance-weight W]\n"
    "                         [--weak-classifiers N] [--selectors N]\n";
const char* kAbout =
    "\nTimes the tracker's per-frame update (Tracker::processFrame + Tracker::tracks) on one core against\n"
    "the number of people in view, on random walks seen by a simulated 30 Hz sensor, and prints a\n"
    "markdown table of the median and 95th percentile (thread CPU time and wall-clock microseconds).\n";
}  // namespace

int main(int argc, char** argv)
{
  std::vector<int> people_counts;
  std::string people_text;
  int frames = 900;
  TrackerParams params;
  CommandLine command_line("benchmark_tracker", kUsage, kAbout);
  command_line.options.add_options()("people", po::value(&people_text)->value_name("LIST")->default_value("1,5,10,50"),
                                     "comma-separated people counts, one table row each")(
      "frames", po::value(&frames)->value_name("N")->default_value(900),
      "frames per row, 30 per second; the first second is not timed")(
      "appearance-weight", po::value(&params.appearance_weight)->value_name("W")->default_value(1.0),
      "tracker appearance_weight; 0 switches the AdaBoost classifiers off")(
      "weak-classifiers", po::value(&params.adaboost_weak_classifiers)->value_name("N")->default_value(50),
      "adaboost_weak_classifiers, the pool size per track")(
      "selectors", po::value(&params.adaboost_selectors)->value_name("N")->default_value(10),
      "adaboost_selectors per track");
  command_line.parse(argc, argv);
  for (const double count : command_line.numbers("--people", people_text, 0, "LIST"))
  {
    if (count < 1 || count != std::floor(count))
      command_line.usageError("--people needs whole numbers of at least 1, got '" + people_text + "'");
    people_counts.push_back(static_cast<int>(count));
  }
  const int warmup = static_cast<int>(kRate);
  if (frames <= warmup || people_counts.empty())
  {
    std::fprintf(stderr, "need more than %d frames and at least one people count\n", warmup);
    return 2;
  }

#ifdef __linux__
  // One core, as the target says; the tracker itself is single-threaded.
  cpu_set_t cpus;
  CPU_ZERO(&cpus);
  CPU_SET(std::max(sched_getcpu(), 0), &cpus);
  sched_setaffinity(0, sizeof(cpus), &cpus);
#endif

  std::printf(
      "Tracker update time per frame (processFrame + tracks), one core, %d frames at 30 Hz after a 1 s warm-up;\n"
      "appearance_weight %.2f, AdaBoost %d weak classifiers, %d selectors, %d features.\n\n",
      frames - warmup, params.appearance_weight, params.adaboost_weak_classifiers, params.adaboost_selectors,
      params.adaboost_feature_bank_size);
  std::printf(
      "| people in view | CPU median us/frame | CPU p95 us/frame | wall median us | wall p95 us | tracks (mean) |\n");
  std::printf("|---:|---:|---:|---:|---:|---:|\n");
  for (int people : people_counts)
  {
    const std::vector<Frame> stream = simulate(people, frames, 1234u + people);
    Tracker tracker(params);
    tracker.setWarningHandler(nullptr);
    std::vector<double> cpu, wall;
    double tracks_sum = 0.0;
    for (int k = 0; k < frames; ++k)
    {
      const double cpu_start = threadCpuMicroseconds();
      const auto start = std::chrono::steady_clock::now();
      tracker.processFrame(stream[k].stamp, "camera_rgb_optical_frame", stream[k].detections);
      const std::vector<TrackOutput> tracks = tracker.tracks(stream[k].stamp);
      const auto end = std::chrono::steady_clock::now();
      const double cpu_end = threadCpuMicroseconds();
      if (k < warmup)
        continue;
      cpu.push_back(cpu_end - cpu_start);
      wall.push_back(std::chrono::duration<double, std::micro>(end - start).count());
      tracks_sum += tracks.size();
    }
    std::printf("| %d | %.0f | %.0f | %.0f | %.0f | %.1f |\n", people, percentile(cpu, 0.5), percentile(cpu, 0.95),
                percentile(wall, 0.5), percentile(wall, 0.95), tracks_sum / cpu.size());
  }
  return 0;
}
