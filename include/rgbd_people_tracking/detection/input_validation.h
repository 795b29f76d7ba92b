// Checks of incoming messages before any library reads them (ROS-free: plain layouts in, the problem
// out). A malformed PointCloud2 or Image read by pcl::fromROSMsg or cv_bridge reads past its buffer,
// so every stage checks the layout first and refuses the message, naming the problem.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "rgbd_people_tracking/common/kind_throttle.h"
#include "rgbd_people_tracking/detection/types.h"

namespace rgbd_people_tracking
{
// Why a message was refused: `kind` is a short stable name (one throttle and one count each),
// `detail` the exact problem with the offending values.
struct InputProblem
{
  std::string kind;
  std::string detail;
};
using InputCheck = std::optional<InputProblem>;

// sensor_msgs/PointField datatypes.
enum class FieldType : uint8_t
{
  kInt8 = 1,
  kUint8 = 2,
  kInt16 = 3,
  kUint16 = 4,
  kInt32 = 5,
  kUint32 = 6,
  kFloat32 = 7,
  kFloat64 = 8
};

// Bytes of one element of a PointField datatype; 0 when the datatype is unknown.
uint32_t fieldTypeSize(uint8_t datatype);

struct CloudFieldLayout
{
  std::string name;
  uint32_t offset = 0;
  uint8_t datatype = 0;
  uint32_t count = 1;
};

// What a sensor_msgs/PointCloud2 says about its buffer.
struct CloudLayout
{
  uint32_t width = 0, height = 0, point_step = 0, row_step = 0;
  bool is_bigendian = false;
  uint64_t data_size = 0;
  std::vector<CloudFieldLayout> fields;
};

// Slightly above 1280x1024 (the largest Kinect-class depth image).
constexpr uint64_t kDefaultMaxCloudPoints = 1400000;
// Above 4K (3840x2160): RGB cameras beside the depth sensor often have more pixels than it.
constexpr uint64_t kDefaultMaxImagePixels = 10000000;

bool hostIsBigEndian();

// The buffer holds exactly row_step * height bytes, each row width * point_step, each field lies
// within point_step; x, y, z are FLOAT32, rgb / rgba 4 bytes; the byte order is the host's;
// at most `max_points` points. All arithmetic in 64 bits.
InputCheck checkCloudLayout(const CloudLayout& cloud, uint64_t max_points);

// What a sensor_msgs/Image says about its buffer. `bytes_per_pixel` is 0 for an unknown encoding.
struct ImageLayout
{
  uint32_t width = 0, height = 0, step = 0;
  std::string encoding;
  uint32_t bytes_per_pixel = 0;
  uint64_t data_size = 0;
};

// Known encoding, non-empty, at most `max_pixels`, step >= width * bytes_per_pixel, data exactly
// step * height bytes.
InputCheck checkImageLayout(const ImageLayout& image, uint64_t max_pixels);

// A sensor_msgs/CameraInfo's size and row-major camera matrix K.
struct CameraInfoLayout
{
  uint32_t width = 0, height = 0;
  std::array<double, 9> K{};
};

// Non-empty size of at most `max_pixels`; fx, fy finite and positive (and below 1e5 px), cx, cy
// finite within the image, K of the form [fx s cx; 0 fy cy; 0 0 1].
InputCheck checkCameraInfo(const CameraInfoLayout& info, uint64_t max_pixels);

// Finite coefficients, a non-zero normal, and a sensor (the origin) between min_sensor_height and
// max_sensor_height m above the plane.
InputCheck checkGroundPlane(const Eigen::Vector4f& coefficients, float min_sensor_height, float max_sensor_height);

// A plane agrees with `reference` (e.g. the floor of the robot's base from tf) when their normals are
// within max_angle_deg and the sensor's heights above them within max_height_difference m.
InputCheck checkGroundPlaneAgainst(const GroundPlane& plane, const GroundPlane& reference, float max_angle_deg,
                                   float max_height_difference);

// Counts refused messages per input and decides which refusals are logged: the first of each
// (input, kind), then at most one per `report_interval` s, with the number suppressed in between.
// One per stage instance, so several instances in one process do not silence each other.
class RefusalLog
{
public:
  explicit RefusalLog(double report_interval = 5.0) : report_interval_(report_interval) {}

  // Counts one refusal; true when it should be logged now, with `suppressed` set to the number of
  // refusals of this (input, kind) not logged since the last report.
  bool refuse(const std::string& input, const std::string& kind, double now, long* suppressed = nullptr);

  std::map<std::string, long> refusalsByInput() const;
  long total() const;

private:
  double report_interval_;
  mutable std::mutex mutex_;
  KindThrottle<std::pair<std::string, std::string>> kinds_;  // (input, kind)
  std::map<std::string, long> by_input_;
  long total_ = 0;
};
}  // namespace rgbd_people_tracking
