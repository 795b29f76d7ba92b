// Small statistics the command-line tools print (detect_cloud, the benchmarks).
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace rgbd_people_tracking
{
// The median of `v` (the mean of the two middle values when even); 0 for none.
inline double median(std::vector<double> v)
{
  if (v.empty())
    return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
}  // namespace rgbd_people_tracking
