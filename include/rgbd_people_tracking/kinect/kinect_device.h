// A Kinect v1 through libfreenect, ROS-free: opens device N, streams RGB (640x480 rgb8) and depth
// (640x480, millimetres) to two handlers. Depth is libfreenect's registration to the RGB camera
// when the library offers FREENECT_DEPTH_REGISTERED; otherwise (Debian's fakenect 0.5.3 has only
// the 11-bit mode) the raw disparity converted with a DisparityModel, in the depth camera's pixels.
// Not thread-safe: open(), processEvents() and close() from one thread; the handlers run inside
// processEvents().
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "rgbd_people_tracking/kinect/kinect_depth.h"

struct _freenect_context;
struct _freenect_device;

namespace rgbd_people_tracking
{
struct KinectDeviceOptions
{
  int index = 0;             // which Kinect (freenect_open_device's index)
  DisparityModel disparity;  // for the 11-bit fallback
};

class KinectDevice
{
public:
  static constexpr int kWidth = 640, kHeight = 480;
  // `data` is valid during the call only: kWidth * kHeight depth values (mm, 0 = none) or rgb triples.
  using DepthHandler = std::function<void(const std::uint16_t* millimetres, std::uint32_t device_timestamp)>;
  using VideoHandler = std::function<void(const std::uint8_t* rgb, std::uint32_t device_timestamp)>;

  KinectDevice(KinectDeviceOptions options, DepthHandler depth_handler, VideoHandler video_handler);
  ~KinectDevice();
  KinectDevice(const KinectDevice&) = delete;
  KinectDevice& operator=(const KinectDevice&) = delete;

  // Opens and starts the device: "" on success, else why not (no Kinect, cannot open it, ...).
  std::string open();
  bool isOpen() const { return device_ != nullptr; }
  // true: libfreenect registers depth to RGB; false: the 11-bit disparity, converted here.
  bool registeredDepth() const { return registered_; }
  // Handles what the device sent, waiting at most `timeout_ms`: "" on success, else the error.
  std::string processEvents(int timeout_ms);
  void close();

private:
  static void depthCallback(_freenect_device* device, void* depth, std::uint32_t timestamp);
  static void videoCallback(_freenect_device* device, void* video, std::uint32_t timestamp);

  KinectDeviceOptions options_;
  DepthHandler depth_handler_;
  VideoHandler video_handler_;
  _freenect_context* context_ = nullptr;
  _freenect_device* device_ = nullptr;
  bool registered_ = false;
  std::vector<std::uint16_t> depth_buffer_;  // where libfreenect writes each depth frame
  std::vector<std::uint16_t> millimetres_;   // the 11-bit fallback's converted frame
};
}  // namespace rgbd_people_tracking
