#include "rgbd_people_tracking/kinect/kinect_depth.h"

#include <cmath>
#include <limits>

namespace rgbd_people_tracking
{
double DisparityModel::depthMetres(std::uint16_t raw) const
{
  if (raw >= kNoReading || raw >= offset)
    return 0.0;
  return 8.0 * baseline * focal / (offset - raw);
}

std::uint16_t DisparityModel::rawDisparity(double depth_metres) const
{
  if (!std::isfinite(depth_metres) || depth_metres <= 0.0)
    return kNoReading;
  const double raw = std::round(offset - 8.0 * baseline * focal / depth_metres);
  if (raw < 0.0 || raw >= kNoReading || raw >= offset)
    return kNoReading;
  return static_cast<std::uint16_t>(raw);
}

void disparityToMillimetres(const std::uint16_t* raw, std::size_t count, const DisparityModel& model,
                            std::uint16_t* millimetres)
{
  // A lookup table: 2048 divisions instead of 307200 per VGA frame.
  std::uint16_t table[DisparityModel::kNoReading + 1];
  for (std::uint16_t value = 0; value <= DisparityModel::kNoReading; ++value)
  {
    const double mm = std::round(model.depthMetres(value) * 1000.0);
    table[value] = mm > std::numeric_limits<std::uint16_t>::max() ? 0 : static_cast<std::uint16_t>(mm);
  }
  for (std::size_t i = 0; i < count; ++i)
    millimetres[i] = raw[i] > DisparityModel::kNoReading ? 0 : table[raw[i]];
}
}  // namespace rgbd_people_tracking
