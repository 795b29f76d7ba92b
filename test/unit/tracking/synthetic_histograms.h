// Colour histograms of synthetic people for the tracker's gtests: shirt, trousers and skin colours
// (RGB in [0, 1]) with per-pixel noise, binned like the detector's histograms.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <random>
#include <vector>

namespace rgbd_people_tracking
{
namespace test
{
constexpr int kBins = 4;  // per channel, as the detector publishes by default

// kBins^3 bins, normalized.
inline std::vector<float> personHistogram(std::mt19937& random, const Eigen::Vector3d& shirt,
                                          const Eigen::Vector3d& trousers)
{
  std::normal_distribution<double> noise(0.0, 0.07);
  std::uniform_real_distribution<double> part(0.0, 1.0);
  const Eigen::Vector3d skin(0.85, 0.65, 0.55);
  std::vector<float> histogram(kBins * kBins * kBins, 0.0f);
  const int pixels = 300;
  for (int p = 0; p < pixels; ++p)
  {
    const double u = part(random);
    const Eigen::Vector3d base = u < 0.55 ? shirt : (u < 0.9 ? trousers : skin);
    int index = 0;
    for (int c = 0; c < 3; ++c)
    {
      const double v = std::min(std::max(base[c] + noise(random), 0.0), 0.999);
      index = index * kBins + static_cast<int>(v * kBins);
    }
    histogram[index] += 1.0f / pixels;
  }
  return histogram;
}

const Eigen::Vector3d kRed(0.8, 0.15, 0.15), kGreen(0.2, 0.7, 0.25), kBlue(0.15, 0.2, 0.6), kDark(0.15, 0.15, 0.15);
}  // namespace test
}  // namespace rgbd_people_tracking
