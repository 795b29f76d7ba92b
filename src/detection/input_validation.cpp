#include "rgbd_people_tracking/detection/input_validation.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

namespace rgbd_people_tracking
{
namespace
{
template <typename... Parts>
InputProblem problem(const std::string& kind, const Parts&... parts)
{
  std::ostringstream detail;
  (detail << ... << parts);
  return InputProblem{kind, detail.str()};
}

const char* fieldTypeName(uint8_t datatype)
{
  static const char* names[] = {"unknown", "INT8", "UINT8", "INT16", "UINT16", "INT32", "UINT32", "FLOAT32", "FLOAT64"};
  return datatype <= 8 ? names[datatype] : names[0];
}
}  // namespace

uint32_t fieldTypeSize(uint8_t datatype)
{
  switch (static_cast<FieldType>(datatype))
  {
    case FieldType::kInt8:
    case FieldType::kUint8:
      return 1;
    case FieldType::kInt16:
    case FieldType::kUint16:
      return 2;
    case FieldType::kInt32:
    case FieldType::kUint32:
    case FieldType::kFloat32:
      return 4;
    case FieldType::kFloat64:
      return 8;
  }
  return 0;
}

bool hostIsBigEndian()
{
  const uint16_t one = 1;
  uint8_t first;
  std::memcpy(&first, &one, 1);
  return first == 0;
}

InputCheck checkCloudLayout(const CloudLayout& c, uint64_t max_points)
{
  const uint64_t points = uint64_t(c.width) * c.height;  // two 32-bit factors: no overflow in 64 bits
  if (points > std::numeric_limits<uint32_t>::max())
    return problem("cloud size overflow", "width * height = ", c.width, " * ", c.height, " = ", points,
                   " overflows 32 bits");
  if (points > max_points)
    return problem("cloud too large", c.width, "x", c.height, " = ", points, " points, more than max_points ",
                   max_points);
  if (c.point_step == 0)
    return problem("cloud point_step 0", "point_step is 0");
  if (uint64_t(c.row_step) < uint64_t(c.width) * c.point_step)
    return problem("cloud row_step too small", "row_step ", c.row_step, " < width * point_step = ", c.width, " * ",
                   c.point_step);
  const uint64_t expected = uint64_t(c.row_step) * c.height;
  if (c.data_size != expected)
    return problem("cloud data size", "data has ", c.data_size, " bytes, row_step * height = ", c.row_step, " * ",
                   c.height, " = ", expected);
  if (c.is_bigendian != hostIsBigEndian())
    return problem("cloud byte order", "is_bigendian is ", c.is_bigendian ? "true" : "false",
                   ", the host's byte order is the other");
  bool has_xyz[3] = {false, false, false};
  for (const CloudFieldLayout& f : c.fields)
  {
    const uint32_t size = fieldTypeSize(f.datatype);
    if (size == 0)
      return problem("cloud field datatype", "field '", f.name, "' has unknown datatype ", int(f.datatype));
    const uint64_t end = uint64_t(f.offset) + uint64_t(size) * f.count;
    if (end > c.point_step)
      return problem("cloud field outside point", "field '", f.name, "' (offset ", f.offset, ", ", f.count, " x ", size,
                     " bytes) ends at byte ", end, ", past point_step ", c.point_step);
    const bool coordinate = f.name.size() == 1 && f.name[0] >= 'x' && f.name[0] <= 'z';
    if (coordinate)
    {
      if (f.datatype != uint8_t(FieldType::kFloat32) || f.count != 1)
        return problem("cloud xyz datatype", "field '", f.name, "' is ", f.count, " x ", fieldTypeName(f.datatype),
                       ", must be 1 x FLOAT32");
      has_xyz[f.name[0] - 'x'] = true;
    }
    if ((f.name == "rgb" || f.name == "rgba") && (size != 4 || f.count != 1))
      return problem("cloud rgb datatype", "field '", f.name, "' is ", f.count, " x ", fieldTypeName(f.datatype),
                     ", must be 4 bytes (FLOAT32 or UINT32)");
  }
  if (!has_xyz[0] || !has_xyz[1] || !has_xyz[2])
    return problem("cloud without xyz", "has no x, y, z fields");
  return std::nullopt;
}

InputCheck checkImageLayout(const ImageLayout& i, uint64_t max_pixels)
{
  if (i.bytes_per_pixel == 0)
    return problem("image encoding", "unknown encoding '", i.encoding, "'");
  if (i.width == 0 || i.height == 0)
    return problem("image empty", "size ", i.width, "x", i.height);
  const uint64_t pixels = uint64_t(i.width) * i.height;
  if (pixels > max_pixels)
    return problem("image too large", i.width, "x", i.height, " = ", pixels, " pixels, more than ", max_pixels);
  if (uint64_t(i.step) < uint64_t(i.width) * i.bytes_per_pixel)
    return problem("image step too small", "step ", i.step, " < width * bytes per pixel = ", i.width, " * ",
                   i.bytes_per_pixel, " (", i.encoding, ")");
  const uint64_t expected = uint64_t(i.step) * i.height;
  if (i.data_size != expected)
    return problem("image data size", "data has ", i.data_size, " bytes, step * height = ", i.step, " * ", i.height,
                   " = ", expected);
  return std::nullopt;
}

InputCheck checkCameraInfo(const CameraInfoLayout& info, uint64_t max_pixels)
{
  if (info.width == 0 || info.height == 0)
    return problem("camera_info size", "size ", info.width, "x", info.height);
  if (uint64_t(info.width) * info.height > max_pixels)
    return problem("camera_info size", "size ", info.width, "x", info.height, " is more than ", max_pixels, " pixels");
  for (double k : info.K)
    if (!std::isfinite(k))
      return problem("camera_info K", "K has a non-finite element");
  const double fx = info.K[0], fy = info.K[4], cx = info.K[2], cy = info.K[5];
  if (!(fx > 0.0 && fy > 0.0 && fx < 1e5 && fy < 1e5))
    return problem("camera_info focal length", "fx ", fx, ", fy ", fy, " (must be in (0, 1e5) px)");
  if (cx < 0.0 || cx > info.width || cy < 0.0 || cy > info.height)
    return problem("camera_info principal point", "cx ", cx, ", cy ", cy, " outside the ", info.width, "x", info.height,
                   " image");
  if (info.K[3] != 0.0 || info.K[6] != 0.0 || info.K[7] != 0.0 || info.K[8] != 1.0)
    return problem("camera_info K", "K is not of the form [fx s cx; 0 fy cy; 0 0 1]");
  return std::nullopt;
}

InputCheck checkGroundPlane(const Eigen::Vector4f& c, float min_sensor_height, float max_sensor_height)
{
  if (!c.allFinite())
    return problem("ground plane not finite", "coefficients [", c.transpose(), "] are not all finite");
  const float norm = c.head<3>().norm();
  if (!(norm > 1e-6f) || !std::isfinite(norm))
    return problem("ground plane normal", "normal (", c.head<3>().transpose(), ") is zero or its length overflows");
  const float height = std::abs(c[3]) / norm;
  if (height < min_sensor_height)
    return problem("ground plane through sensor", "plane [", c.transpose(), "] passes ", height,
                   " m from the sensor (sensor_height_range starts at ", min_sensor_height, " m)");
  if (height > max_sensor_height)
    return problem("ground plane too far", "plane [", c.transpose(), "] puts the sensor ", height,
                   " m above the floor (sensor_height_range ends at ", max_sensor_height, " m)");
  return std::nullopt;
}

InputCheck checkGroundPlaneAgainst(const GroundPlane& plane, const GroundPlane& reference, float max_angle_deg,
                                   float max_height_difference)
{
  const float cosine = std::clamp(plane.upNormal().dot(reference.upNormal()), -1.0f, 1.0f);
  const float angle = std::acos(cosine) * 180.0f / float(M_PI);
  const float height = plane.heightAbove(Eigen::Vector3f::Zero());
  const float reference_height = reference.heightAbove(Eigen::Vector3f::Zero());
  if (angle > max_angle_deg || std::abs(height - reference_height) > max_height_difference)
    return problem("ground plane disagrees with tf", "plane [", plane.coefficients.transpose(), "] is ", angle,
                   " deg and ", std::abs(height - reference_height), " m from the base frame's floor in tf (at most ",
                   max_angle_deg, " deg, ", max_height_difference, " m)");
  return std::nullopt;
}

bool RefusalLog::refuse(const std::string& input, const std::string& kind, double now, long* suppressed)
{
  std::lock_guard<std::mutex> lock(mutex_);
  ++total_;
  ++by_input_[input];
  return kinds_.allow({input, kind}, report_interval_, now, suppressed);
}

std::map<std::string, long> RefusalLog::refusalsByInput() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return by_input_;
}

long RefusalLog::total() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return total_;
}
}  // namespace rgbd_people_tracking
